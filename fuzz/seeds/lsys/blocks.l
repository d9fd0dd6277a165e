#define STEPS 4
#define W(x) #(x)
/* statement blocks, variables and a stochastic choice */
Lsystem: 1
Seed: 3
derivation length: STEPS
Start: {n = 0; i = 0; while (i < 3) {n = n + ran(1); i = i + 1;}}
StartEach: {s = Q;}
consider: AB[]
Axiom: W(0.5)A(1)?P(0,0,0)
A(x) > B : {y = x * 2;} y > 1 {z = trunc(y);} --> F(z)[+(sin(30) * 90)B]A(x + 1) : 0.7
A(x) --> AB : 0.3
AB --> C
homomorphism no warnings
maximum depth: 2
C --> F(1)D
D --> ,F
endlsystem
