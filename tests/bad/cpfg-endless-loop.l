Lsystem: 1
Start: {i = 0; while (i < 1) {i = i * 1;}}
Axiom: F
endlsystem
