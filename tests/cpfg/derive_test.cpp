// cpfg's derivation: predecessors of several modules, its contexts, single-precision
// parameters, statement blocks and variables in scan order, its random sequences,
// decomposition, homomorphism depth and the cut. Expected strings are worked out by hand; the
// random ones from drand48's recurrence x' = (0x5DEECE66D x + 11) mod 2^48.
#include <cmath>
#include <string>

#include "cpfg/cpfg_support.hpp"

using lsys::test::cpfg_text;

namespace {

std::string lsystem(const std::string& body) {
  return "Lsystem: 1\n" + body + "endlsystem\n";
}

}  // namespace

TEST_CASE("a predecessor of several modules consumes them all, scanning left to right") {
  // AAB: A at 0 is followed by A, not B; AB at 1 becomes C.
  CHECK(cpfg_text(lsystem("Axiom: AAB\nAB --> C\n"), 1) == "AC");
  // ABB: AB at 0, then B alone; the B it consumed is not rewritten again.
  CHECK(cpfg_text(lsystem("Axiom: ABB\nAB --> C\nB --> D\n"), 1) == "CD");
  CHECK(cpfg_text(lsystem("Axiom: A(1)B(2)\nA(x)B(y) --> C(x+y)\n"), 1) == "C(3)");
}

TEST_CASE("contexts: brackets always shape the left, and shape the right unless ignored") {
  // Under 'consider: AB' the brackets are not considered: the right context walks into [B].
  CHECK(cpfg_text(lsystem("Consider: AB\nAxiom: A[B]C\nA > B --> X\n"), 1) == "X[B]C");
  // Listing them keeps branches whole: A's right neighbour on its axis is C.
  CHECK(cpfg_text(lsystem("Consider: AB[]\nAxiom: A[B]C\nA > B --> X\n"), 1) == "A[B]C");
  // The left context of C skips the branch [B] whatever the list says.
  CHECK(cpfg_text(lsystem("Consider: AC\nAxiom: A[B]C\nA < C --> Y\n"), 1) == "A[B]Y");
}

TEST_CASE("parameters are kept in single precision, as cpfg keeps them") {
  // The float nearest 0.1 is not the double 0.1; the float nearest 0.5 is 0.5.
  CHECK(cpfg_text(lsystem("Axiom: A(0.1)A(0.5)\nA(x) : x == 0.1 || x == 0.5 --> B\n"), 1) ==
        "A(0.1)B");
}

TEST_CASE("blocks run in scan order, and variables keep their values across modules") {
  // The pre-condition block runs for the production tried; the post-condition block once it
  // is chosen, before the successor. n counts the A's rewritten so far in the step.
  CHECK(cpfg_text(lsystem("Start: {n = 0;}\nAxiom: AAA\nA : {n = n + 1;} * --> B(n)\n"), 1) ==
        "B(1)B(2)B(3)");
  // A(1): y = 2, the condition fails; A(2): y = 4, then z = 5.
  CHECK(cpfg_text(lsystem("Axiom: A(1)A(2)\nA(x) : {y = x*2;} y > 2 {z = y + 1;} --> B(z)\n"), 1) ==
        "A(1)B(5)");
  // A production may assign to its own parameters.
  CHECK(cpfg_text(lsystem("Axiom: A(1)\nA(x) : {x = x + 1;} * --> B(x)\n"), 1) == "B(2)");
}

TEST_CASE("while, do and if/else in Start:, and an axiom that reads the variables") {
  // while: s = 0+1+2+3 = 6; do: 12, then 24 (no longer < 20); if: t = 1.
  CHECK(cpfg_text(lsystem("Start: {i = 0; s = 0; while (i < 4) {s = s + i; i = i + 1;}\n"
                          "  do {s = s * 2;} while (s < 20); if (s > 20) {t = 1;} else {t = 2;}}\n"
                          "Axiom: A(s, t)\n"),
                  0) == "A(24,1)");
}

TEST_CASE("Q is the step, StartEach: and EndEach: run around every step") {
  CHECK(cpfg_text(lsystem("derivation length: 3\nAxiom: A\nA --> AB(Q)\n"), 2) == "AB(2)B(1)");
  // n is 0 through step 1 and 1 through step 2 (EndEach: adds one after each).
  CHECK(cpfg_text(lsystem("Start: {n = 0;}\nEndEach: {n = n + 1;}\nAxiom: A\nA --> AB(n)\n"), 2) ==
        "AB(1)B(0)");
  CHECK(cpfg_text(lsystem("Start: {n = 5;}\nStartEach: {n = n * 2;}\nAxiom: A\nA --> B(n)\n"), 1) ==
        "B(10)");
}

TEST_CASE("a stochastic L-system draws drand48 once at every position, from state 0") {
  // Draws: 11/2^48 = 3.9e-14, 0.000985, 0.0416 (drand48 unseeded, as cpfg runs headless).
  // Weights 0.01 and 0.99 (total 1): a draw of r picks B when r - 0.01 <= 0. X draws too.
  const std::string source = lsystem("Seed: 7\nAxiom: AXA\nA --> B : 0.01\nA --> C : 0.99\n");
  CHECK(cpfg_text(source, 1) == "BXC");
  // Without X the third draw is never made: both A's take the first two draws.
  CHECK(cpfg_text(lsystem("Seed: 7\nAxiom: AA\nA --> B : 0.01\nA --> C : 0.99\n"), 1) == "BB");
}

TEST_CASE("ran and nran follow cpfg's sequence; srand restarts it") {
  // erand48 from srand48(0)'s state (0x330E): first 0.1708280361, kept as the float
  // 0.17082803; the first nran is its mean.
  CHECK(cpfg_text(lsystem("Axiom: A(ran(1), nran(3, 1))\n"), 0) == "A(0.17082803,3)");
  // srand(0) gives the same state again, so ran(1) repeats its first value.
  CHECK(cpfg_text(lsystem("Start: {x = ran(1); srand(0); y = ran(1);}\nAxiom: A(x - y)\n"), 0) ==
        "A(0)");
}

TEST_CASE("bran and biran draw from the same sequence") {
  // bran(2, 3) from the first two erand48 draws (0.170828, 0.749902), accepted at once:
  // lambda = sqrt((12 - 5) / 3), V = log(u1 / (1 - u1)) / lambda, Y = 2 exp(V),
  // Y / (3 + Y) = 0.1915968528, kept as the float 0.19159685.
  CHECK(cpfg_text(lsystem("Axiom: A(bran(2, 3))\n"), 0) == "A(0.19159685)");
  // biran(2, 0.5) counts the draws at most 0.5 of two: 0.170828 is, 0.749902 is not.
  CHECK(cpfg_text(lsystem("Axiom: A(biran(2, 0.5), biran(0, 1))\n"), 0) == "A(1,0)");
}

TEST_CASE("a homomorphism's own seed: its chosen productions draw from a sequence of their own") {
  // erand48 from (3 << 16 | 0x330E): 0.78323495, then 0.8636734 (as floats). The
  // conditions draw from the derivation's sequence, so the two B's take the own sequence's
  // first two values.
  const std::string source =
      lsystem("Axiom: AA\nhomomorphism\nseed: 3\nA : ran(1) < 2 --> B(ran(1))\n");
  CHECK(cpfg_text(source, 0, true) == "B(0.78323495)B(0.8636734)");
  // Without it the successor continues the derivation's: its first draw 0.17082803 went to
  // the condition, its second is 0.749902.
  CHECK(cpfg_text(lsystem("Axiom: A\nhomomorphism\nA : ran(1) < 2 --> B(ran(1))\n"), 0, true) ==
        "B(0.749902)");
}

TEST_CASE("an object production ('-o>') rewrites as '-->' does") {
  CHECK(cpfg_text(lsystem("Axiom: A\nA -o> BC\nhomomorphism\nB -o> D\n"), 1, true) == "DC");
}

TEST_CASE("decomposition applies to what each step writes, not to the axiom") {
  const std::string source = lsystem("Axiom: A\nA --> AS\ndecomposition\nS --> F[+F]\n");
  CHECK(cpfg_text(source, 0) == "A");
  CHECK(cpfg_text(source, 1) == "AF[+F]");
}

TEST_CASE("stop() ends the derivation after its step where cpfg's window draws, not under -g") {
  // Step 2 rewrites A(1), whose block calls stop(1): the window stops with A(2); cpfg -g goes
  // on to the derivation length; a stop in Start: stops nothing.
  const std::string source = lsystem(
      "derivation length: 5\nStart: {stop(1);}\nAxiom: A(0)\n"
      "A(n) : {if (n == 1) {stop(1);}} 1 --> A(n+1)\n");
  lsys::CompileOptions window;
  window.cpfg_window = true;
  CHECK(cpfg_text(source, -1, false, window) == "A(2)");
  CHECK(cpfg_text(source) == "A(5)");
}

TEST_CASE("a decomposition goes as deep as cpfg allows, thousands of levels") {
  // X(n) writes A and X(n-1), which decomposes again: 3000 levels below the step.
  const std::string source = lsystem(
      "Axiom: S\nS --> X(3000)\ndecomposition\nmaximum depth: 15000\nX(n) : n > 0 --> AX(n-1)\n");
  CHECK(cpfg_text(source, 1) == std::string(3000, 'A') + "X(0)");
}

TEST_CASE("the homomorphism goes as deep as 'maximum depth:' allows") {
  const std::string body = "Axiom: A\nA --> A\nhomomorphism\n";
  CHECK(cpfg_text(lsystem(body + "A --> B\nB --> C\n"), 0, true) == "B");
  CHECK(cpfg_text(lsystem(body + "maximum depth: 2\nA --> B\nB --> C\n"), 0, true) == "C");
  // A run of modules it writes is matched as one predecessor.
  CHECK(cpfg_text(lsystem(body + "maximum depth: 2\nA --> ST\nST --> F\n"), 0, true) == "F");
}

TEST_CASE("in a ring L-system contexts go on round the ends of the string") {
  const std::string rules = "Axiom: ABC\nA < C --> X\nC > A --> Y\nB > A --> Z\n";
  CHECK(cpfg_text(lsystem(rules), 1) == "ABC");
  // C's right neighbour round the end is A (Y first, in file order: C > A comes after A < C,
  // whose left context B is not A); A's left is C, B's right is C.
  CHECK(cpfg_text(lsystem("ring lsystem\n" + rules), 1) == "ABY");
}

TEST_CASE("a bare '%' cuts the rest of its branch, and keeps the bracket that closes it") {
  CHECK(cpfg_text(lsystem("Axiom: A[B%CD]E%F\n"), 1) == "A[B]E");
}

TEST_CASE("func and tfunc read the functions the view file names, by cpfg's bisection") {
  const auto dir = lsys::test::fresh_dir("cpfg-func");
  // Control points on y = 2x, evenly spaced: the B-spline is the line itself, and the first
  // bisection point, the parameter 0.5, lies at x = 0.5 by symmetry, so func(1, 0.5) = 1.
  lsys::test::write_file(dir / "line.func",
                         "fver 1 1\nname: line\nsamples: 0\nflip: off\npoints: 4\n"
                         "0 0 1\n0.333333 0.666667 1\n0.666667 1.333333 1\n1 2 1\n");
  lsys::test::write_file(dir / "plant.v", "function: line.func\n");
  lsys::test::write_file(dir / "plant.l",
                         "Lsystem: 1\nAxiom: A(func(1, 0.5), func(1, 0.25), func(2, 0.5), "
                         "func(1, 7), tfunc(1, 0.25))\nendlsystem\n");
  lsys::Compilation c = lsys::compile_file((dir / "plant.l").string());
  REQUIRE(c.program.has_value());
  lsys::derive::Options o;
  const lsys::derive::Result r = lsys::derive::derive(*c.program, o);
  std::vector<double> v;
  r.string.for_each(*c.program, [&](lsys::ir::SymbolId, const double* p) { v.assign(p, p + 5); });
  CHECK(v[0] == 1);
  // Within 0.001 of x = 0.25 on the line: y within 0.002 of 0.5.
  CHECK(std::fabs(v[1] - 0.5) <= 0.002);
  CHECK(v[2] == 0);                     // no function 2: cpfg gives 0
  CHECK(std::fabs(v[3] - 2) <= 0.002);  // x is clamped to 1
  // tfunc reads x within the item's [start, end]: [0, 1] in cpfg's galleries, func's.
  CHECK(v[4] == v[1]);
  std::filesystem::remove_all(dir);
}

TEST_CASE("arrays of Define: are set before Start:, subscripts clamped to their sizes") {
  // a[7] is clamped to a[2]; m is row by row, m[1][2] the sixth value; z is all 0.
  CHECK(cpfg_text(lsystem("Define: { array a[3] = {1, 2, 3}, m[2][3] = {1, 2, 3, 4, 5, 6};\n"
                          "\tarray z[2]; }\n"
                          "Start: {a[1] = a[1] * 10; m[1][0] = -1;}\n"
                          "Axiom: A(a[0], a[1], a[2], a[7], m[1][2], m[1][0], m[0][1], z[1])\n"),
                  0) == "A(1,20,3,3,6,-1,2,0)");
  CHECK(lsys::test::first_error(lsystem("Define: { array a[2]; }\nAxiom: A(a[0][1])\n")) ==
        "3:10: array 'a' has 1 dimension, given 2 subscripts");
}

TEST_CASE("'=' in a right context goes on at the end of the current branch") {
  // B's right context [C=]D: into the branch, C, then past the rest of it (E) to its ']'.
  CHECK(cpfg_text(lsystem("Consider: BCD[]\nAxiom: B[CE]D\nB > [C=]D --> X\n"), 1) == "X[CE]D");
  CHECK(cpfg_text(lsystem("Consider: BCD[]\nAxiom: B[CE]E\nB > [C=]D --> X\n"), 1) == "B[CE]E");
}

TEST_CASE("curveX/Y/Z read a view file's curve by its length, curveGAL its total length") {
  const auto dir = lsys::test::fresh_dir("cpfg-curve");
  // A line from (0, 0, 0) to (3, 0, 6) whose end points are repeated three times, so that the
  // B-spline runs from one to the other: length 3 sqrt(5); half way along is (1.5, 0, 3).
  lsys::test::write_file(dir / "line.con",
                         "points: 4\ndimension: 4\ntype: bspline\n0 0 0 3\n1 0 2 1\n2 0 4 1\n"
                         "3 0 6 3\n");
  lsys::test::write_file(dir / "plant.v", "curve: line.con 200\n");
  lsys::test::write_file(dir / "plant.l",
                         "Lsystem: 1\nStart: {l = curveGAL(1);}\n"
                         "Axiom: A(l, curveX(1, 0.5), curveZ(1, 0.5), curveY(1, 1), curveGAL(2))\n"
                         "endlsystem\n");
  lsys::Compilation c = lsys::compile_file((dir / "plant.l").string());
  REQUIRE(c.program.has_value());
  const lsys::derive::Result r = lsys::derive::derive(*c.program, lsys::derive::Options{});
  std::vector<double> v;
  r.string.for_each(*c.program, [&](lsys::ir::SymbolId, const double* p) { v.assign(p, p + 5); });
  CHECK(v[0] == doctest::Approx(3 * std::sqrt(5.0)).epsilon(1e-6));
  CHECK(v[1] == doctest::Approx(1.5).epsilon(1e-3));
  CHECK(v[2] == doctest::Approx(3).epsilon(1e-3));
  CHECK(v[3] == 0);
  CHECK(v[4] == 0);  // no curve 2
  std::filesystem::remove_all(dir);
}
