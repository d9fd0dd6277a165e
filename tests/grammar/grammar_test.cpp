// The grammar (grammar/include/lsys/grammar/grammar.hpp) against LANGUAGE.md: the PEGTL
// analysis of the rules, then modules, productions and statements through the compiler's
// public API (parse_source / compile_source) and the derived text of tiny programs. Tokens
// and expressions are expression_test.cpp's.
#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <fmt/format.h>
#include <tao/pegtl.hpp>
#include <tao/pegtl/contrib/analyze.hpp>

#include "lsys/compiler/compile.hpp"
#include "lsys/compiler/parse.hpp"
#include "lsys/compiler/printer.hpp"
#include "lsys/grammar/grammar.hpp"
#include "support.hpp"

namespace {

namespace g = lsys::grammar;
namespace pegtl = tao::pegtl;
using lsys::test::compile_ok;
using lsys::test::derive_text;

// The module names of the axiom of `source` (parsed, not compiled).
std::vector<std::string> axiom_names(const std::string& source) {
  lsys::ParsedSource p = lsys::parse_source("test.lsys", source);
  INFO(source);
  REQUIRE_FALSE(p.diagnostics.has_errors());
  for (const lsys::ast::Statement& st : p.file.statements)
    if (const auto* a = std::get_if<lsys::ast::Axiom>(&st.body)) {
      std::vector<std::string> names;
      for (const lsys::ast::Module& m : a->modules) names.push_back(m.name);
      return names;
    }
  FAIL("no axiom in the source");
  return {};
}

// The only production of `source`, parsed.
lsys::ast::Production only_production(const std::string& source) {
  lsys::ParsedSource p = lsys::parse_source("test.lsys", source);
  INFO(source);
  REQUIRE_FALSE(p.diagnostics.has_errors());
  std::vector<lsys::ast::Production> found;
  for (const lsys::ast::Statement& st : p.file.statements)
    if (const auto* pr = std::get_if<lsys::ast::Production>(&st.body)) found.push_back(*pr);
  REQUIRE(found.size() == 1);
  return found.front();
}

}  // namespace

TEST_CASE("grammar: PEGTL analysis of statement_line finds no problems") {
  // analyze() counts rules that may loop without consuming input (e.g. star<opt<...>>).
  CHECK(pegtl::analyze<g::statement_line>(0) == 0);
  CHECK(pegtl::analyze<g::expr>(0) == 0);
  CHECK(pegtl::analyze<g::production>(0) == 0);
}

TEST_CASE("grammar: module sequences split into modules") {
  using V = std::vector<std::string>;
  // LANGUAGE.md: "FF[+A]" is F F [ + A ]. (The contract says "five"; it is six modules:
  // two F, the brackets, '+' and A.)
  CHECK(axiom_names("axiom: FF[+A]") == V{"F", "F", "[", "+", "A", "]"});
  CHECK(compile_ok("axiom: FF[+A]").axiom.size() == 6);
  // Spaces between modules mean nothing.
  CHECK(axiom_names("axiom: F F [ + A ]") == axiom_names("axiom: FF[+A]"));
  CHECK(derive_text("axiom: F F [ + A ]", 0) == "FF[+A]");
  // A declared multi-letter name is one module: Apex(2) F.
  CHECK(axiom_names("module Apex(l)\naxiom: Apex(2)F") == V{"Apex", "F"});
  CHECK(compile_ok("module Apex(l)\naxiom: Apex(2)F").axiom.size() == 2);
  CHECK(derive_text("module Apex(l)\naxiom: Apex(2)F", 0) == "Apex(2) F");
  // Without the declaration the run is split into letters.
  CHECK(axiom_names("axiom: Apex") == V{"A", "p", "e", "x"});
  // Longest declared name first.
  CHECK(axiom_names("module A, AB, ABC\naxiom: ABCABA") == V{"ABC", "AB", "A"});
  CHECK(axiom_names("module AB\naxiom: AAB") == V{"A", "AB"});
  // '@' followed by letters is one module.
  CHECK(axiom_names("axiom: @O(2)") == V{"@O"});
  CHECK(compile_ok("axiom: @O(2)").axiom.size() == 1);
  CHECK(axiom_names("axiom: F@O(1)F") == V{"F", "@O", "F"});
  // Every turtle symbol is a one-character module, with and without spaces.
  const V turtle{"+", "-", "&", "^", "\\", "/", "|", "$", "[",
                 "]", "!", ";", "'", "{",  "}", ".", "~", "%"};
  CHECK(axiom_names("axiom: + - & ^ \\ / | $ [ ] ! ; ' { } . ~ %") == turtle);
  CHECK(axiom_names("axiom: +-&^\\/|$[]!;'{}.~%") == turtle);
  CHECK(derive_text("axiom: + - & ^ \\ / | $ [ ] ! ; ' { } . ~ %", 0) == "+-&^\\/|$[]!;'{}.~%");
  // Turtle symbols take parameters, numbers as double precision.
  CHECK(derive_text("axiom: +(25.7) F(1.5) !(0.125) ;(2) ~(3)", 0) ==
        "+(25.7)F(1.5)!(0.125);(2)~(3)");
  // Parameters are expressions; several are separated by commas; F() has none.
  CHECK(derive_text("axiom: A(1, 2+3, -4) F()", 0) == "A(1, 5, -4)F");
}

TEST_CASE("grammar: split_name_run") {
  lsys::DeclaredNames names{"AB", "ABC", "Fl"};
  using L = std::vector<std::size_t>;
  CHECK(lsys::split_name_run("ABCAB", names).lengths == L{3, 2});
  CHECK(lsys::split_name_run("FlF", names).lengths == L{2, 1});
  CHECK(lsys::split_name_run("FFF", {}).lengths == L{1, 1, 1});
  CHECK_FALSE(lsys::split_name_run("FFF", {}).bad.has_value());
  lsys::NameRunSplit bad = lsys::split_name_run("F2", {});
  REQUIRE(bad.bad.has_value());
  CHECK(*bad.bad == 1);
  CHECK(lsys::split_name_run("a_b", {}).bad == std::optional<std::size_t>(1));
}

TEST_CASE("grammar: the arity of a module is part of its identity") {
  // F and F(2) are different modules: the production of F does not rewrite F(2).
  CHECK(derive_text("axiom: F F(2)\nF --> G", 1) == "GF(2)");
  CHECK(derive_text("axiom: F F(2)\nF(x) --> G(x+1)", 1) == "FG(3)");
}

TEST_CASE("grammar: productions with contexts, conditions and probabilities") {
  // Both contexts.
  CHECK(derive_text("axiom: ABC\nA < B > C --> D", 1) == "ADC");
  CHECK(derive_text("axiom: CBA\nA < B > C --> D", 1) == "CBA");
  CHECK(derive_text("axiom: ABA\nA < B > C --> D", 1) == "ABA");
  // One context.
  CHECK(derive_text("axiom: ABxB\nA < B --> D", 1) == "ADxB");
  CHECK(derive_text("axiom: BCBx\nB > C --> D", 1) == "DCBx");
  // Contexts of several modules, and with parameters bound to formals.
  CHECK(derive_text("axiom: ABCD\nAB < C > D --> E", 1) == "ABED");
  CHECK(derive_text("axiom: A(1)B(2)C(4)\nA(x) < B(y) > C(z) --> B(x+y+z)", 1) == "A(1)B(7)C(4)");
  // '*' is an empty context.
  CHECK(derive_text("axiom: AB\n* < A > B --> C", 1) == "CB");
  CHECK(derive_text("axiom: A\n* < A > B --> C", 1) == "A");
  CHECK(derive_text("axiom: A\nA > * --> C", 1) == "C");
  CHECK(derive_text("axiom: A\n* < A > * --> C", 1) == "C");
  {
    lsys::ast::Production p = only_production("* < A > * --> C");
    CHECK(p.left.empty());
    CHECK(p.right.empty());
    CHECK(p.predecessor.name == "A");
  }
  // Conditions.
  CHECK(derive_text("axiom: A(2)A(0)A(1)\nA(x) : x > 1 --> B", 1) == "BA(0)A(1)");
  CHECK(derive_text("axiom: A(2)A(0)\nA(x) : x > 1 --> B\nA(x) --> C", 1) == "BC");
  CHECK(derive_text("axiom: A(3)\nA(x) : x > 1 && x < 5 --> B(x*2)", 1) == "B(6)");
  CHECK(derive_text("axiom: A(1)B(5)\nA(x) < B(y) : y > x --> C(y-x)", 1) == "A(1)C(4)");
  // Productions of one predecessor are tried in source order.
  CHECK(derive_text("axiom: A\nA --> B\nA --> C", 1) == "B");
  // Probabilities: a production of probability 0 is never drawn.
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    INFO(seed);
    CHECK(derive_text("axiom: AAAAAAAA\nA --> B : 0\nA --> C : 1", 1, 1, seed) == "CCCCCCCC");
  }
  {
    lsys::ast::Production p = only_production("A(x) : x > 1 --> B(x) : 0.5");
    REQUIRE(p.condition.has_value());
    REQUIRE(p.probability.has_value());
    CHECK(lsys::print_expr(*p.condition) == "x > 1");
    CHECK(lsys::print_expr(*p.probability) == "0.5");
    REQUIRE(p.successor.size() == 1);
    CHECK(p.successor[0].name == "B");
  }
  // An empty successor erases the module.
  CHECK(derive_text("axiom: ABA\nB -->", 1) == "AA");
  CHECK(derive_text("axiom: ABA\nB --> : 1", 1) == "AA");
}

TEST_CASE("grammar: the three arrows") {
  for (const char* arrow : {"-->", "->", "\xE2\x86\x92"}) {
    INFO(arrow);
    CHECK(derive_text(fmt::format("axiom: A\nA {} B[-F]", arrow), 1) == "B[-F]");
    CHECK(derive_text(fmt::format("axiom: A(1)\nA(x){}F(x)-F", arrow), 1) == "F(1)-F");
  }
  // '-' right before an arrow is a module, not part of the arrow.
  CHECK(derive_text("axiom: A\nA --> F- : 1", 1) == "F-");
  CHECK(derive_text("axiom: -\n- --> +", 1) == "+");
  CHECK(derive_text("axiom: -\n--->+", 1) == "+");  // '-' then '-->'
}

TEST_CASE("grammar: every statement of LANGUAGE.md") {
  SUBCASE("lsystem: and Lsystem:") {
    CHECK(compile_ok("lsystem: honda\naxiom: F").name == "honda");
    CHECK(compile_ok("Lsystem: tree_2\naxiom: F").name == "tree_2");
  }
  SUBCASE("define and tables") {
    CHECK(derive_text("define x = 1.5\naxiom: F(x)", 0) == "F(1.5)");
    lsys::ir::Program p = compile_ok("define T = [1, 2.5, 3]\naxiom: F");
    REQUIRE(p.tables.size() == 1);
    CHECK(p.tables[0] == std::vector<double>{1, 2.5, 3});
    CHECK(p.table_names == std::vector<std::string>{"T"});
  }
  SUBCASE("derivation length:") {
    CHECK(compile_ok("derivation length: 3\naxiom: F").derivation_length == 3);
    CHECK(compile_ok("define n = 2\nderivation length: n*2\naxiom: F").derivation_length == 4);
    CHECK(derive_text("derivation length: 3\naxiom: A\nA --> AB") == "ABBB");
    CHECK(compile_ok("axiom: F").derivation_length == 0);
  }
  SUBCASE("axiom: and Axiom:") {
    CHECK(derive_text("axiom: F(1)", 0) == "F(1)");
    CHECK(derive_text("Axiom: F(2)", 0) == "F(2)");
    CHECK(derive_text("define a = 3\naxiom: F(a*2)", 0) == "F(6)");
  }
  SUBCASE("seed:") {
    CHECK(compile_ok("seed: 7\naxiom: F").seed == 7);
    CHECK(compile_ok("axiom: F").seed == 0);
  }
  SUBCASE("angle:") {
    CHECK(compile_ok("angle: 25.7\naxiom: F").angle == 25.7);
    CHECK(compile_ok("axiom: F").angle == 90);
  }
  SUBCASE("ignore: and consider:") {
    // Without ignore the '+' between A and B hides the left context.
    CHECK(derive_text("axiom: A+B\nA < B --> C", 1) == "A+B");
    CHECK(derive_text("ignore: +\naxiom: A+B\nA < B --> C", 1) == "A+C");
    CHECK(derive_text("ignore: + -F\naxiom: A+F-B\nA < B --> C", 1) == "A+F-C");
    CHECK(derive_text("consider: AB\naxiom: A+B\nA < B --> C", 1) == "A+C");
    CHECK(derive_text("consider: B\naxiom: A+B\nA < B --> C", 1) == "A+B");
    lsys::ir::Program p = compile_ok("ignore: +\naxiom: A+B");
    CHECK(p.skipped_in_context[p.find("+", 0)]);
    CHECK_FALSE(p.skipped_in_context[p.find("A", 0)]);
    lsys::ir::Program q = compile_ok("consider: A\naxiom: A+B[C]");
    CHECK_FALSE(q.skipped_in_context[q.find("A", 0)]);
    CHECK(q.skipped_in_context[q.find("+", 0)]);
    CHECK(q.skipped_in_context[q.find("B", 0)]);
    CHECK_FALSE(q.skipped_in_context[q.find("[", 0)]);  // brackets are never skipped
    CHECK_FALSE(q.skipped_in_context[q.find("]", 0)]);
  }
  SUBCASE("module") {
    lsys::ir::Program p =
        compile_ok("module Apex(l), Bud, Leaf(a, b)\naxiom: Apex(1) Bud Leaf(1, 2)");
    CHECK(p.find("Apex", 1) != lsys::ir::kNoSymbol);
    CHECK(p.find("Bud", 0) != lsys::ir::kNoSymbol);
    CHECK(p.find("Leaf", 2) != lsys::ir::kNoSymbol);
    CHECK(derive_text("module Apex(l)\naxiom: Apex(1)\nApex(l) --> F(l) Apex(l*2)", 2) ==
          "F(1) F(2) Apex(4)");
  }
  SUBCASE("include") {
    std::filesystem::path dir = lsys::test::fresh_dir("grammar-include");
    lsys::test::write_file(dir / "consts.lsys", "define a = 3\nmodule Bud\n");
    lsys::test::write_file(dir / "main.lsys", "include \"consts.lsys\"\naxiom: F(a) Bud\n");
    lsys::Compilation c = lsys::compile_file((dir / "main.lsys").string());
    INFO(lsys::test::diagnostics_text(c));
    REQUIRE(c.program.has_value());
    CHECK(c.program->find("Bud", 0) != lsys::ir::kNoSymbol);
    CHECK(c.program->axiom_params == std::vector<double>{3});
    // An include is searched in the library paths after the including file's folder.
    std::filesystem::path lib = lsys::test::fresh_dir("grammar-include-lib");
    lsys::test::write_file(lib / "lib.lsys", "define b = 4\n");
    lsys::CompileOptions o;
    o.library_paths = {lib.string()};
    lsys::Compilation d =
        lsys::compile_source((dir / "other.lsys").string(), "include \"lib.lsys\"\naxiom: F(b)", o);
    INFO(lsys::test::diagnostics_text(d));
    REQUIRE(d.program.has_value());
    CHECK(d.program->axiom_params == std::vector<double>{4});
    // '#' inside the quoted path is not a comment.
    lsys::ParsedSource ps = lsys::parse_source("test.lsys", "include \"a#b.lsys\"  # real\n");
    REQUIRE(ps.file.statements.size() == 1);
    const auto* inc = std::get_if<lsys::ast::Include>(&ps.file.statements[0].body);
    REQUIRE(inc != nullptr);
    CHECK(inc->path == "a#b.lsys");
    CHECK(ps.file.statements[0].comment == "real");
    std::filesystem::remove_all(dir);
    std::filesystem::remove_all(lib);
  }
  SUBCASE("productions:, interpretation:, decomposition: and maximum depth:") {
    lsys::ir::Program p = compile_ok(
        "axiom: A\nA --> B\ninterpretation:\nmaximum depth: 3\nA --> C\nB --> C\n"
        "decomposition:\nmaximum depth: 4\nC --> D\nproductions:\nB --> A\nC --> A");
    CHECK(p.productions.rules.size() == 3);
    CHECK(p.interpretation.rules.size() == 2);
    CHECK(p.decomposition.rules.size() == 1);
    CHECK(p.interpretation.maximum_depth == 3);
    CHECK(p.decomposition.maximum_depth == 4);
    // Default depths are 1.
    lsys::ir::Program q = compile_ok("axiom: A\ninterpretation:\nA --> B");
    CHECK(q.interpretation.maximum_depth == 1);
    CHECK(q.productions.rules.empty());
    CHECK(q.interpretation.rules.size() == 1);
  }
  SUBCASE("endlsystem") {
    CHECK(derive_text("lsystem: x\naxiom: A\nA --> B\nendlsystem", 1) == "B");
  }
  SUBCASE("tropism:") {
    lsys::ir::Program p = compile_ok("tropism: 0 0 -2, 0.22\naxiom: F");
    CHECK(p.has_tropism);
    CHECK(p.tropism == std::array<double, 3>{0, 0, -1});  // normalised
    CHECK(p.tropism_strength == 0.22);
    lsys::ir::Program q = compile_ok("define e = 0.5\ntropism: 3, 0, -4, e\naxiom: F");
    CHECK(q.tropism[0] == doctest::Approx(0.6));
    CHECK(q.tropism[1] == 0);
    CHECK(q.tropism[2] == doctest::Approx(-0.8));
    CHECK(q.tropism_strength == 0.5);
    CHECK_FALSE(compile_ok("axiom: F").has_tropism);
  }
}

TEST_CASE("grammar: continuation lines while '(' or '[' is open") {
  CHECK(derive_text("axiom: A(1,\n  2) [\n  F\n  ]\nA(x, y) --> B(x +\n   y)", 1) == "B(3)[F]");
  CHECK(derive_text("define T = [1,\n  2,\n  3]\naxiom: F(T[2])", 0) == "F(3)");
  CHECK(derive_text("axiom: A\nA --> F[+F\n  [-F]]  # nested, with a comment\n", 1) == "F[+F[-F]]");
  // A comment on a continuation line is kept (above the statement).
  lsys::ParsedSource p = lsys::parse_source("test.lsys", "axiom: A(1,  # one\n  2)  # two\n");
  REQUIRE(p.file.statements.size() == 1);
  CHECK(p.file.statements[0].comment == "one");
  CHECK(p.file.statements[0].lines_before == std::vector<lsys::ast::Line>{{false, "two"}});
  // A line that starts a statement ends the continuation even while a bracket is open.
  lsys::Compilation c = lsys::compile_source("test.lsys", "axiom: F[\nF --> G\n");
  REQUIRE(c.diagnostics.all().size() == 1);
  CHECK(c.diagnostics.all()[0].span.line == 1);
}

TEST_CASE("grammar: comments and blank lines") {
  const std::string source =
      "# a header comment\n"
      "\n"
      "lsystem: c  # after a statement\n"
      "axiom: F#no space\n"
      "   # indented comment\n"
      "\n\n"
      "F --> FF # last\n"
      "# trailing\n";
  CHECK(derive_text(source, 1) == "FF");
  lsys::ParsedSource p = lsys::parse_source("test.lsys", source);
  REQUIRE_FALSE(p.diagnostics.has_errors());
  REQUIRE(p.file.statements.size() == 3);
  using Lines = std::vector<lsys::ast::Line>;
  // Blank lines are kept where they are, runs of them as one.
  CHECK(p.file.statements[0].lines_before == Lines{{false, "a header comment"}, {true, ""}});
  CHECK(p.file.statements[0].comment == "after a statement");
  CHECK(p.file.statements[1].comment == "no space");
  CHECK(p.file.statements[1].lines_before.empty());
  CHECK(p.file.statements[2].lines_before == Lines{{false, "indented comment"}, {true, ""}});
  CHECK(p.file.statements[2].comment == "last");
  CHECK(p.file.trailing_lines == Lines{{false, "trailing"}});
  CHECK(lsys::print(p.file, p.names) ==
        "# a header comment\n\nlsystem: c  # after a statement\naxiom: F    # no space\n"
        "# indented comment\n\nF --> FF  # last\n# trailing\n");
  // Windows line ends.
  CHECK(derive_text("axiom: A\r\nA --> B # c\r\n", 1) == "B");
}

TEST_CASE("grammar: '*' as a condition is no condition (cpfg)") {
  CHECK(derive_text("axiom: A(1)\n* < A(x) > * : * --> B(x)\n", 1) == "B(1)");
  lsys::ParsedSource p = lsys::parse_source("test.lsys", "axiom: A\nA : * --> B\n");
  REQUIRE(p.file.statements.size() == 2);
  CHECK(lsys::print(p.file, p.names) == "axiom: A\nA --> B\n");
}

TEST_CASE("grammar: cpfg spellings: a numbered Lsystem and homomorphism:") {
  const char* src = "Lsystem: 1\nAxiom: A\nA --> B\nhomomorphism:\nB --> F\nendlsystem\n";
  lsys::ir::Program p = lsys::test::compile_ok(src);
  CHECK(p.name == "1");
  CHECK(p.interpretation.rules.size() == 1);
  lsys::ParsedSource ps = lsys::parse_source("test.lsys", src);
  CHECK(lsys::print(ps.file, ps.names) ==
        "lsystem: 1\naxiom: A\nA --> B\ninterpretation:\nB --> F\nendlsystem\n");
}
