#define W(x) #(x)
Lsystem: 1
Axiom: W(1, 2)F
endlsystem
