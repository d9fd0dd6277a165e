#define A 2
#if A * 3 > 5 && defined(A)
#define LEN(x) ((x) + A)
#else
#define LEN(x) 0
#endif
Lsystem: 7
Derivation Length: 3
Axiom: X(LEN(1))%
X(l) : l < 10 --> F(l)[-X(l * 1.5)]	%
	X(l / 2)
decomposition
X(l) : l > 4 --> G(l)_X(l - 4)
EndLsystem
