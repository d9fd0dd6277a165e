// How the cpfg front end reads a file: cpfg's spellings, lines continued by a tab, its
// one-character modules, `*`, its operators and functions, and what it refuses (at the
// construct's line and column). Expected strings are worked out by hand.
#include <string>

#include "cpfg/cpfg_support.hpp"

using lsys::test::cpfg_text;
using lsys::test::first_error;

TEST_CASE("cpfg's spellings of the statements are read") {
  const std::string source =
      "Lsystem: 7\n"
      "Derivation Length: 2\n"
      "Consider: AB\n"
      "Axiom: A\n"
      "A --> AB\n"
      "B --> *\n"
      "Homomorphism: no warnings\n"
      "Maximum depth: 1\n"
      "A --> F\n"
      "EndLsystem\n";
  CHECK(cpfg_text(source) == "AB");
  CHECK(cpfg_text(source, -1, true) == "FB");
}

TEST_CASE("a line that starts with a tab goes on with the line above") {
  const std::string source = "Lsystem: 1\nAxiom: A\nA --> F\n\t[+F]\n\tF\n  B\nendlsystem\n";
  // "  B" starts with blanks, not a tab: it is a line of its own, and not a production.
  CHECK(first_error(source) == "6:3: expected '-->' in this production");
  CHECK(cpfg_text("Lsystem: 1\nAxiom: A\nA --> F\n\t[+F]\n\tF\nendlsystem\n", 1) == "F[+F]F");
}

TEST_CASE("every character but < > : * ( ) and blanks is a module of its own") {
  // '#', ',', '_', '=', digits: modules; @ with its letters and ?P as cpfg's turtle groups them.
  CHECK(cpfg_text("Lsystem: 1\nAxiom: #(0.5),_=9@Gc(3)@O(1)?P(0,0,0)\nendlsystem\n", 0) ==
        "#(0.5),_=9@Gc(3)@O(1)?P(0,0,0)");
  // A blank between a module and its parameters changes nothing.
  CHECK(cpfg_text("Lsystem: 1\nAxiom: F (2) + (30)\nendlsystem\n", 0) == "F(2)+(30)");
}

TEST_CASE("a module's parameter count is part of it") {
  // A and A(x) are different modules: each production rewrites only its own.
  CHECK(cpfg_text("Lsystem: 1\nAxiom: A A(1) A(1,2)\nA --> B\nA(x) --> C(x+1)\nendlsystem\n", 1) ==
        "BC(2)A(1,2)");
}

TEST_CASE("cpfg's operators: '^' binds left and below unary minus, '<>' is not-equal") {
  CHECK(cpfg_text("Lsystem: 1\nAxiom: A(-2^2, 2^3^2, 2*3^2, 1<>2, 3 == 3 ? 7 : 8)\nendlsystem\n",
                  0) == "A(4,64,18,1,7)");
}

TEST_CASE("cpfg's functions: degrees, rounding trunc, sign, integer %, division by 0") {
  CHECK(cpfg_text("Lsystem: 1\nAxiom: A(sin(90), cos(180), atan(1), trunc(2.5), trunc(-2.7))"
                  "\nendlsystem\n",
                  0) == "A(1,-1,45,3,-3)");
  CHECK(cpfg_text("Lsystem: 1\nAxiom: A(sign(-3), sign(0), 7 % 2.5, -7 % 2, 5 / 0, fabs(-2))"
                  "\nendlsystem\n",
                  0) == "A(-1,0,1,-1,5,2)");
}

TEST_CASE("what is not supported yet is refused where it is written") {
  const std::string head = "Lsystem: 1\nAxiom: A\n";
  CHECK(first_error(head + "A --> F(inblob(1, 2))\nendlsystem\n") ==
        "3:9: cpfg's function 'inblob' is not supported yet");
  CHECK(first_error("Lsystem: 1\nDefine: { external x; }\nAxiom: A\nendlsystem\n") ==
        "2:11: cpfg's 'external' (an enclosing L-system's variables) is not supported yet");
}

TEST_CASE("cpfg's syntax errors are named at their line and column") {
  CHECK(first_error("Axiom: A\n") == "1:1: a cpfg file starts with 'Lsystem: NAME'");
  CHECK(first_error("Lsystem: 1\nAxiom: A()\nendlsystem\n") ==
        "2:8: 'A()': cpfg needs a parameter inside the parentheses");
  CHECK(first_error("Lsystem: 1\nA --> B\nAxiom: A\nendlsystem\n") ==
        "2:1: expected 'Axiom:' before the productions (cpfg reads the header up to the axiom)");
  CHECK(first_error("Lsystem: 1\nAxiom: A\nA --> B\n") == "3:8: the L-system has no 'endlsystem'");
  CHECK(first_error("Lsystem: 1\nAxiom: A\nA : {x = 1; --> B\nendlsystem\n") ==
        "3:13: expected a statement");
  CHECK(first_error("Lsystem: 1\nAxiom: A\nhomomorphism\ndecomposition\nendlsystem\n") ==
        "4:1: cpfg needs the decomposition before the homomorphism");
}

TEST_CASE("a probability without 'Seed:' is ignored, as cpfg does, with a warning") {
  lsys::Compilation c =
      lsys::test::compile_cpfg("Lsystem: 1\nAxiom: A\nA --> B : 0.1\nA --> C : 0.9\nendlsystem\n");
  REQUIRE(c.program.has_value());
  REQUIRE(c.diagnostics.all().size() == 2);
  CHECK(c.diagnostics.all()[0].severity == lsys::Severity::Warning);
  CHECK(cpfg_text("Lsystem: 1\nAxiom: A\nA --> B : 0.1\nA --> C : 0.9\nendlsystem\n", 1) == "B");
}

TEST_CASE("what is read but left out is said once, at its first use") {
  const std::string source = "Lsystem: 1\nAxiom: A?E(1)@Tx(2)\nA --> A?E(2)@L(\"x\")\nendlsystem\n";
  lsys::Compilation c = lsys::test::compile_cpfg(source);
  REQUIRE(c.program.has_value());
  const std::string derived = lsys::test::diagnostics_text(c);
  CHECK(derived.find("test.l:2:9: warning: '?E' is answered by an environment program") !=
        std::string::npos);
  CHECK(derived.find("test.l:3:") == std::string::npos);  // once
  CHECK(derived.find("'@Tx'") == std::string::npos);      // not drawn, not said
  lsys::CompileOptions window;
  window.cpfg_window = true;
  const std::string drawn = lsys::test::diagnostics_text(lsys::test::compile_cpfg(source, window));
  CHECK(drawn.find("test.l:2:14: warning: cpfg's '@Tx' is not drawn by lsys") != std::string::npos);
  CHECK(drawn.find("test.l:3:13: warning: cpfg's '@L' is not drawn by lsys") != std::string::npos);
  // '{(0)' is a polygon; '{(4)' one of cpfg's spline curves, left out.
  const std::string curves = "Lsystem: 1\nAxiom: {(0)f}(0){(4)f}(4)\nendlsystem\n";
  const std::string said = lsys::test::diagnostics_text(lsys::test::compile_cpfg(curves, window));
  CHECK(said.find("test.l:2:17: warning: cpfg's spline curves") != std::string::npos);
  CHECK(said.find("test.l:2:8:") == std::string::npos);
}
