// cpfg's sub-L-systems: the modules between '?(n, s)' and the matching '$' are rewritten by
// L-system n of the file, with its own ignore: list, decomposition and homomorphism, and drawn
// s times as large. Expected strings and lengths are worked out by hand from those rules.
#include <filesystem>
#include <sstream>
#include <string>

#include "cpfg_support.hpp"
#include "lsys/grow/grow.hpp"

using lsys::test::cpfg_text;
using lsys::test::first_error;

namespace {

// The first L-system (1) with `main`, then L-system 2 with `sub`.
std::string two(const std::string& main, const std::string& sub) {
  return "Lsystem: 1\n" + main + "endlsystem\nLsystem: 2\nAxiom: X\n" + sub + "endlsystem\n";
}

}  // namespace

TEST_CASE("the modules after '?(n)' up to its '$' are rewritten by L-system n") {
  // A: main's B; ?(2) main's (none); A inside: 2's C; $ 2's (none); A after: main's B.
  CHECK(cpfg_text(two("Axiom: A?(2)A$A\nA --> B\n", "A --> C\n"), 1) == "B?(2)C$B");
  // '?(n)' is rewritten by the L-system around it, '$' by the sub-L-system it ends.
  CHECK(cpfg_text(two("Axiom: ?(2)$\n?(n) --> G?(n)\n$ --> E\n", "$ --> F\n"), 1) == "G?(2)F");
  // What a step writes after '?(2)' is the sub-L-system's only from the next step on.
  CHECK(cpfg_text(two("Axiom: A\nA --> ?(2)A$\n", "A --> C\n"), 1) == "?(2)A$");
  CHECK(cpfg_text(two("Axiom: A\nA --> ?(2)A$\n", "A --> C\n"), 2) == "?(2)C$");
  // Nested: ?(3) inside 2; an unmatched '$' is ignored (main's D rewrites what follows).
  const std::string three = two("Axiom: D?(2)D?(3)D$D$D$D\nD --> M\n", "D --> S\n") +
                            "Lsystem: 3\nAxiom: X\nD --> T\nendlsystem\n";
  CHECK(cpfg_text(three, 1) == "M?(2)S?(3)T$S$M$M");
}

TEST_CASE("a sub-L-system's contexts follow its own ignore: list, across '?' and '$'") {
  // Contexts see '?(2)' as a module: B is not A's left neighbour...
  CHECK(cpfg_text(two("Axiom: B?(2)A$\n", "B < A --> D\n"), 1) == "B?(2)A$");
  // ...unless the sub-L-system ignores '?'; the first L-system's list does not count there.
  CHECK(cpfg_text(two("Axiom: B?(2)A$\n", "ignore: ?\nB < A --> D\n"), 1) == "B?(2)D$");
  CHECK(cpfg_text(two("ignore: ?\nAxiom: B?(2)A$\n", "B < A --> D\n"), 1) == "B?(2)A$");
}

TEST_CASE("a sub-L-system's derivation length, axiom and variables are its own") {
  // The first L-system's length (1) counts; the sub-L-system's 5 and axiom X do not.
  CHECK(cpfg_text(two("derivation length: 1\nAxiom: ?(2)A$\n",
                      "derivation length: 5\nA --> AA\n")) == "?(2)AA$");
  // x is the first L-system's variable, not the sub-L-system's; Q (the step) is everyone's.
  CHECK(cpfg_text(two("derivation length: 1\nStart: {x = 5;}\nAxiom: A?(2)A$\nA --> B(x, Q)\n",
                      "A --> C(x, Q)\n")) == "B(5,1)?(2)C(0,1)$");
}

TEST_CASE("the cut stops at the '$' that ends its sub-L-system") {
  CHECK(cpfg_text(two("Axiom: ?(2)A%B[C]$C\n", ""), 1) == "?(2)A$C");
  // Inside the cut a whole sub-L-system is cut with it.
  CHECK(cpfg_text(two("Axiom: A%?(2)B$C\n", ""), 1) == "A");
}

TEST_CASE("decomposition and homomorphism are the current L-system's") {
  const std::string main = "Axiom: A?(2)A$A\nA --> A\ndecomposition\nA --> P\n";
  CHECK(cpfg_text(two(main, "A --> A\ndecomposition\nA --> Q\n"), 1) == "P?(2)Q$P");
  const std::string homo = "Axiom: A?(2)A$A\nhomomorphism\nA --> M\n";
  CHECK(cpfg_text(two(homo, "homomorphism\nA --> S\n"), 0, true) == "M?(2)S$M");
  // Without a homomorphism of the first L-system cpfg applies none.
  CHECK(cpfg_text(two("Axiom: A?(2)A$A\n", "homomorphism\nA --> S\n"), 0, true) == "A?(2)A$A");
}

TEST_CASE("an unknown or recursive sub-L-system stops the derivation with its position") {
  lsys::Compilation c = lsys::test::compile_cpfg(two("Axiom: A?(7)A$\n", ""));
  REQUIRE(c.program.has_value());
  lsys::derive::Options o;
  o.steps = 1;
  CHECK_THROWS_WITH(lsys::derive::derive(*c.program, o),
                    "derivation step 1: '?(7)' at position 1 of the string names L-system 7, "
                    "which the file does not have");
  c = lsys::test::compile_cpfg(two("Axiom: ?(2)?(1)A$$\n", ""));
  REQUIRE(c.program.has_value());
  CHECK_THROWS_WITH(lsys::derive::derive(*c.program, o),
                    "derivation step 1: '?(1)' at position 1 of the string enters L-system 1 "
                    "inside itself");
}

TEST_CASE("a sub-L-system's statement blocks are refused; convert names it") {
  CHECK(first_error(two("Axiom: A\n", "Start: {x = 1;}\n")) ==
        "6:1: a sub-L-system's 'Start:' block is not supported (each '?(n)' would keep "
        "variables of its own)");
  const auto dir = lsys::test::fresh_dir("cpfg-sub-convert");
  lsys::test::write_file(dir / "plant.l", two("Axiom: A\n", ""));
  const lsys::Conversion out = lsys::convert_cpfg((dir / "plant.l").string());
  CHECK(!out.text.has_value());
  std::ostringstream text;
  out.diagnostics.render(text, out.sources);
  CHECK(text.str().find("plant.l:4:1: error: cannot be written in .lsys: a second L-system "
                        "(cpfg's sub-L-systems)") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("'?(n, s)' draws the sub-L-system s times as large, and '$' goes back") {
  const auto dir = lsys::test::fresh_dir("cpfg-sub-scale");
  lsys::test::write_file(dir / "plant.v", "initial line width: 2\n");
  // Scales 1, 0.5, 0.5 * 4 = 2, back to 0.5, back to 1: lengths and widths both.
  lsys::test::write_file(dir / "plant.l", two("Axiom: F?(2,0.5)F?(3,4)F$F$F\n", "") +
                                              "Lsystem: 3\nAxiom: X\nendlsystem\n");
  lsys::CompileOptions options;
  options.cpfg_window = true;
  lsys::Compilation c = lsys::compile_file((dir / "plant.l").string(), options);
  INFO(lsys::test::diagnostics_text(c));
  REQUIRE(c.program.has_value());
  const lsys::geom::Geometry g = lsys::grow::grow(*c.program, {}).geometry;
  REQUIRE(g.segments.size() == 5);
  const double scale[] = {1, 0.5, 2, 0.5, 1};
  for (int k = 0; k < 5; ++k) {
    CAPTURE(k);
    CHECK((g.segments[k].end - g.segments[k].start).norm() == doctest::Approx(scale[k]));
    CHECK(g.segments[k].radius == doctest::Approx(scale[k]));
  }
  std::filesystem::remove_all(dir);
}
