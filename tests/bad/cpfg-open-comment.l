Lsystem: 1
/* never closed
Axiom: F
endlsystem
