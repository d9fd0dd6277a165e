Lsystem: 1
Axiom: A
homomorphism
maximum depth: 1000000
A --> AA
endlsystem
