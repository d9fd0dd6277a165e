Lsystem: 1
derivation length: 3
Axiom: A?(2,0.5)B$%C
A --> A?(2,2)B$
B --> BB
homomorphism
seed: 4
A : ran(1) < 2 --> F(ran(1))
endlsystem
Lsystem: 2
Seed: 1
ignore: ?
Axiom: X
A < B --> B(1)
B --> F : 0.5
B --> C : 0.5
decomposition
C --> F[+F]
homomorphism
F -o> G
endlsystem
