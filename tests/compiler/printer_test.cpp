// The canonical printer behind `lsys fmt` (compiler/src/printer.cpp): idempotence on every
// example and on hand-written tricky sources, the same derivation before and after, every
// comment kept, and the canonical text of small inputs written out literally.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "lsys/compiler/compile.hpp"
#include "lsys/compiler/printer.hpp"
#include "support.hpp"

namespace fs = std::filesystem;

namespace {

// fmt: parse (includes are not expanded) and print canonically.
std::string fmt_source(const std::string& text, const std::string& path = "test.lsys") {
  lsys::ParsedSource p = lsys::parse_source(path, text);
  std::ostringstream d;
  p.diagnostics.render(d, p.sources);
  INFO("diagnostics of\n" << text << "\n" << d.str());
  REQUIRE_FALSE(p.diagnostics.has_errors());
  return lsys::print(p.file, p.names);
}

std::string read(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<fs::path> examples() {
  std::vector<fs::path> out;
  for (const auto& e : fs::directory_iterator(std::string(LSYS_SOURCE_DIR) + "/examples"))
    if (e.path().extension() == ".lsys") out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

// Every comment of a parsed file in order: above statements, after them, after the last.
std::vector<std::string> comments(const lsys::ast::File& f) {
  std::vector<std::string> out;
  for (const lsys::ast::Statement& st : f.statements) {
    for (const lsys::ast::Line& l : st.lines_before)
      if (!l.blank) out.push_back(l.comment);
    if (!st.comment.empty()) out.push_back(st.comment);
  }
  for (const lsys::ast::Line& l : f.trailing_lines)
    if (!l.blank) out.push_back(l.comment);
  return out;
}

// The text after each '#' of the source, trimmed (empty comments left out).
std::vector<std::string> raw_comments(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    bool in_string = false;
    for (std::size_t i = 0; i < line.size(); ++i) {
      if (line[i] == '"') in_string = !in_string;
      if (line[i] == '#' && !in_string) {
        std::string c = line.substr(i + 1);
        c.erase(0, c.find_first_not_of(" \t"));
        c.erase(c.find_last_not_of(" \t\r") + 1);
        if (!c.empty()) out.push_back(c);
        break;
      }
    }
  }
  return out;
}

struct Derived {
  std::string derived, interpreted;
  std::uint32_t steps = 0;
};

// The derived string (and its interpretation) at `steps`, or at the largest smaller step
// count whose string stays under 200,000 modules.
Derived derive(const lsys::ir::Program& p, std::uint32_t steps) {
  lsys::derive::Options o;
  o.seed = p.seed;
  o.threads = 1;
  o.max_modules = 200000;
  for (std::uint32_t n = steps;; --n) {
    o.steps = n;
    try {
      lsys::derive::Result r = lsys::derive::derive(p, o);
      lsys::derive::String i = lsys::derive::interpret(p, r.string, o);
      std::ostringstream a, b;
      lsys::derive::write_text(a, p, r.string);
      lsys::derive::write_text(b, p, i);
      return {a.str(), b.str(), n};
    } catch (const lsys::derive::DerivationError&) {
      REQUIRE(n > 0);
    }
  }
}

// Hand-written sources that exercise the printer's rules; each must compile.
const char* const kTricky[] = {
    // comments before and after statements, trailing comments, blank lines
    "# header\n# second line\n\nlsystem: tricky  # name\n\n\n# about the axiom\naxiom: F  # F\n"
    "\n# before a production\nF --> FF   #   spaced comment   \n# the end\n\n# really the end\n",
    "#\n#   indented text\n#\naxiom: F\n#\n",
    "axiom: F\n# a comment directly after\n\nF --> G\n",
    "axiom: F\n\n#\n# after a blank line\nF --> G  #\n\n#trailing, no space\n",
    // continuation lines, with comments on them
    "define T = [1,  # first\n  2,  # second\n  3]\naxiom: A(T[0],\n   T[2]) [\n  F\n]  # done\n"
    "A(x, y) --> B(x +\n  y)\n",
    // multi-letter modules, and one-letter modules that would read as a declared name
    "module Apex(l), Bud, AB\naxiom: Apex(1) Bud A B F AB\nApex(l) --> F(l) [ +Bud ] Apex(l*0.9)\n"
    "A < B --> AB\nBud -->\n",
    "module Fl, Fr\naxiom: Fl\nFl --> Fl+Fr+\nFr --> -Fl-Fr\ninterpretation:\nFl --> F\nFr --> F\n",
    // negative numbers, unary operators, powers, parentheses that are needed or not
    "define a = -1\ndefine b = - -2\ndefine c = (a-b)-a\ndefine d = a-(b-a)\ndefine e = (-2)^2\n"
    "define f = 2^(-1)\ndefine g = -2^2\ndefine h = 2^3^2\ndefine i = (2^3)^2\ndefine j = !(!a)\n"
    "define k = -(a+b)*c\ndefine l = a/(b*c)\ndefine m = (a/b)*c\ndefine n = 7%(5%3)\n"
    "define o = 1-(-a)\ndefine p = (a)*(-b)\ndefine q = -(-(a))\ndefine r = -a^-b\n"
    "axiom: F(a) F(b) F(c) F(d) F(e) F(f) F(g) F(h) F(i) F(j) F(k) F(l) F(m) F(n) F(o) F(p) "
    "F(q) F(r)\n",
    // nested ternaries and logic
    "define a = 1\ndefine b = 0\ndefine t1 = a ? b ? 1 : 2 : 3\ndefine t2 = (a ? b : 1) ? 2 : 3\n"
    "define t3 = a ? 1 : b ? 2 : 3\ndefine t4 = (a || b) && a\ndefine t5 = a || (b && a)\n"
    "define t6 = (a < b) == (b < a)\ndefine t7 = a < (b == 0)\ndefine t8 = (a ? 1 : 2) + 1\n"
    "define t9 = !(a && b)\ndefine t10 = -(a ? 2 : 3)\n"
    "axiom: F(t1) F(t2) F(t3) F(t4) F(t5) F(t6) F(t7) F(t8) F(t9) F(t10)\n",
    // productions of every shape; functions; tables; statements of every kind
    "Lsystem: shapes\ndefine T = [0.5, 1.5]\nseed: 3\nangle: 22.5\nderivation length: 3\n"
    "ignore: + -\ntropism: 0,0,-1,0.2\nAxiom: A(1) B(2) C\n"
    "A(x) < B(y) > C : x < y && y >= 2 --> B(y - x) [ -(x*T[1]) C ] : 1\n"
    "* < A(x) > * : min(x, 2) == 1 -> A(clamp(x + 1, 0, 5))\n"
    "C \xE2\x86\x92 C : 0.5\nC --> : 0.5\n"
    "interpretation:\nmaximum depth: 2\nC --> F(sqrt(abs(-4)))\n"
    "decomposition:\nmaximum depth: 3\nendlsystem\n",
    "axiom: F(1e-3) F(.5) F(2E+2) F(1e21) F(123456789) F(0.1) F(1e-7)\n",
    "axiom: F\nF --> F[+F]F[-F]F\n",
    "axiom:\n",
    // query modules in the axiom, contexts, predecessors, successors and interpretation rules
    "ignore: ?H\naxiom: A ?P(0,0,0)  # asks\nA > ?P(x, y, z) : z < 3 --> F(1) [ ?H(0, 0, 0) ] A "
    "?P(0,0,0)\n?P(x,y,z) -->\ninterpretation:\nA --> ?U(0, 0, 0) F(0.5)\n",
};

void check_idempotent(const std::string& source, const std::string& path = "test.lsys") {
  INFO("source:\n" << source);
  std::string once = fmt_source(source, path);
  INFO("fmt:\n" << once);
  std::string twice = fmt_source(once, path);
  CHECK(twice == once);
  // Every comment survives, in order, through one and two rounds.
  lsys::ParsedSource a = lsys::parse_source(path, source);
  lsys::ParsedSource b = lsys::parse_source(path, once);
  CHECK(comments(b.file) == comments(a.file));
  for (const std::string& c : raw_comments(source)) {
    INFO("comment: " << c);
    CHECK(once.find(c) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("printer: fmt is idempotent and keeps comments on every example") {
  std::vector<fs::path> files = examples();
  REQUIRE(files.size() >= 30);
  for (const fs::path& f : files) {
    INFO(f.string());
    check_idempotent(read(f), f.string());
  }
}

TEST_CASE("printer: fmt does not change what an example derives") {
  for (const fs::path& f : examples()) {
    INFO(f.string());
    lsys::Compilation original = lsys::compile_file(f.string());
    REQUIRE(original.program.has_value());
    std::string printed = fmt_source(read(f), f.string());
    lsys::Compilation formatted = lsys::compile_source(f.string(), printed);
    INFO(lsys::test::diagnostics_text(formatted));
    REQUIRE(formatted.program.has_value());
    CHECK(formatted.diagnostics.all().size() == original.diagnostics.all().size());
    const lsys::ir::Program& p = *original.program;
    const lsys::ir::Program& q = *formatted.program;
    CHECK(q.name == p.name);
    CHECK(q.derivation_length == p.derivation_length);
    CHECK(q.seed == p.seed);
    CHECK(q.angle == p.angle);
    CHECK(q.has_tropism == p.has_tropism);
    CHECK(q.tropism == p.tropism);
    CHECK(q.tropism_strength == p.tropism_strength);
    CHECK(q.skipped_in_context == p.skipped_in_context);
    CHECK(q.productions.rules.size() == p.productions.rules.size());
    CHECK(q.interpretation.rules.size() == p.interpretation.rules.size());
    CHECK(q.decomposition.rules.size() == p.decomposition.rules.size());
    Derived a = derive(p, p.derivation_length);
    Derived b = derive(q, a.steps);
    INFO("n = " << a.steps);
    CHECK(a.steps > 0);
    CHECK(b.steps == a.steps);
    CHECK(b.derived == a.derived);
    CHECK(b.interpreted == a.interpreted);
  }
}

TEST_CASE("printer: fmt is idempotent, keeps comments and the derivation on tricky sources") {
  for (const char* source : kTricky) {
    check_idempotent(source);
    INFO("source:\n" << source);
    lsys::Compilation original = lsys::compile_source("test.lsys", source);
    INFO(lsys::test::diagnostics_text(original));
    REQUIRE(original.program.has_value());
    std::string printed = fmt_source(source);
    lsys::Compilation formatted = lsys::compile_source("test.lsys", printed);
    INFO("fmt:\n" << printed << lsys::test::diagnostics_text(formatted));
    REQUIRE(formatted.program.has_value());
    CHECK(formatted.program->axiom_params == original.program->axiom_params);
    std::uint32_t n = std::max<std::uint32_t>(original.program->derivation_length, 3);
    Derived a = derive(*original.program, n);
    Derived b = derive(*formatted.program, a.steps);
    CHECK(b.derived == a.derived);
    CHECK(b.interpreted == a.interpreted);
  }
}

TEST_CASE("printer: the canonical text of small inputs") {
  struct Row {
    const char* input;
    const char* expected;
  };
  const Row rows[] = {
      // Module sequences of one-letter, parameterless modules are written without spaces.
      {"axiom:F F[ +F ]", "axiom: FF[+F]\n"},
      {"axiom:   F - F\t- F", "axiom: F-F-F\n"},
      // Any parameter spaces the whole sequence.
      {"A(l,w)-->!(w)F(l)", "A(l, w) --> !(w) F(l)\n"},
      {"axiom:F(1)[+F]", "axiom: F(1) [ + F ]\n"},
      // Declared names stay unspaced where they split back the same, not where they don't.
      {"module Fl,Fr\naxiom:Fl\nFl-->Fl+Fr+", "module Fl, Fr\naxiom: Fl\nFl --> Fl+Fr+\n"},
      {"module AB\naxiom: A B AB", "module AB\naxiom: A B AB\n"},
      // "BAB" would split as B AB.
      {"module AB\naxiom: B A B+AB", "module AB\naxiom: B A B+AB\n"},
      {"module AB\naxiom: B B+AB", "module AB\naxiom: BB+AB\n"},
      {"axiom: @O F @O @O", "axiom: @O F@O @O\n"},
      // Query modules always have parameters, so their sequences are spaced; without them
      // (ignore:) they need no space, "?PF" reading back as ?P F.
      {"axiom:A?P(0,0,0)F", "axiom: A ?P(0, 0, 0) F\n"},
      {"A>?P(x,y,z):z<3-->F(1)A?P(0,0,0)", "A > ?P(x, y, z) : z < 3 --> F(1) A ?P(0, 0, 0)\n"},
      {"ignore: ?P F ?U", "ignore: ?PF?U\n"},
      // "A B" must stay apart when AB is a declared module: "AB" would read as one module.
      {"module AB\naxiom: A B", "module AB\naxiom: A B\n"},
      {"module AB\naxiom: A C", "module AB\naxiom: AC\n"},
      // Operators: spaces around all but * / % ^; parentheses only where needed.
      {"define x=(1+2)*3", "define x = (1 + 2)*3\n"},
      {"define x = 1+(2*3)", "define x = 1 + 2*3\n"},
      {"define y = (a-b)-c", "define y = a - b - c\n"},
      {"define z = a-(b-c)", "define z = a - (b - c)\n"},
      {"define z = a-(b+c)", "define z = a - (b + c)\n"},
      {"define z = a/(b*c)", "define z = a/(b*c)\n"},
      {"define z = (a/b)*c", "define z = a/b*c\n"},
      {"define u = (-2)^2", "define u = (-2)^2\n"},
      {"define v = 2^(-1)", "define v = 2^-1\n"},
      {"define w = -2^2", "define w = -2^2\n"},
      {"define w = -(2^2)", "define w = -2^2\n"},
      {"define p = 2^(3^2)", "define p = 2^3^2\n"},
      {"define p = (2^3)^2", "define p = (2^3)^2\n"},
      {"define n = -(-x)", "define n = -(-x)\n"},
      {"define n = !(a==b)", "define n = !(a == b)\n"},
      {"define n = a - -1", "define n = a - -1\n"},
      {"define q = 1?2:(3?4:5)", "define q = 1 ? 2 : 3 ? 4 : 5\n"},
      {"define q = (1?2:3)?4:5", "define q = (1 ? 2 : 3) ? 4 : 5\n"},
      {"define q = (a?b:c)+1", "define q = (a ? b : c) + 1\n"},
      {"define q = (a&&b)||c", "define q = a && b || c\n"},
      {"define q = a&&(b||c)", "define q = a && (b || c)\n"},
      {"define q = (a<b)==c", "define q = a < b == c\n"},
      {"define q = a<(b==c)", "define q = a < (b == c)\n"},
      {"define q = max( a ,b )+T[ i+1 ]", "define q = max(a, b) + T[i + 1]\n"},
      {"define T=[1,2,3]", "define T = [1, 2, 3]\n"},
      // Numbers are printed by value (shortest round trip).
      {"define e = 1e-3 + .5 + 2E+2 + 3.", "define e = 0.001 + 0.5 + 200 + 3\n"},
      // Keywords in canonical spelling; arrows as '-->'; '*' contexts dropped.
      {"Lsystem:x\nAxiom:F", "lsystem: x\naxiom: F\n"},
      {"A->B\nB\xE2\x86\x92"
       "A",
       "A --> B\nB --> A\n"},
      {"* < A > * --> B", "A --> B\n"},
      {"A(x)<B>C:x>1-->D:0.5", "A(x) < B > C : x > 1 --> D : 0.5\n"},
      {"AB<C>D[E]F-->G", "AB < C > D[E]F --> G\n"},
      {"A-->", "A -->\n"},
      {"A-->:0.5", "A --> : 0.5\n"},
      {"ignore:+-F", "ignore: +-F\n"},
      {"consider:A B", "consider: AB\n"},
      {"derivation length:5\nseed:3\nangle:25.7", "derivation length: 5\nseed: 3\nangle: 25.7\n"},
      {"interpretation :\nmaximum depth:2\ndecomposition:\nproductions:",
       "interpretation:\nmaximum depth: 2\ndecomposition:\nproductions:\n"},
      {"tropism: 0,0,-1,0.22", "tropism: 0 0 -1, 0.22\n"},
      {"tropism:1 2 3,e", "tropism: 1 2 3, e\n"},
      {"module Apex(l),Bud", "module Apex(l), Bud\n"},
      {"endlsystem", "endlsystem\n"},
      {"axiom:", "axiom:\n"},
      // Continuation lines are joined.
      {"axiom: A(1,\n   2) [\n F ]", "axiom: A(1, 2) [ F ]\n"},
      // Comments: one space after '#', two spaces before a trailing comment; one blank line
      // is kept between statements, more collapse to one; leading blank lines go.
      {"#c1\naxiom: F    #t", "# c1\naxiom: F  # t\n"},
      {"\n\naxiom: F\n\n\n\nF --> G\n\n\n", "axiom: F\n\nF --> G\n"},
      {"axiom: F\n\n#\n# x\n#\nF --> G", "axiom: F\n\n#\n# x\n#\nF --> G\n"},
      {"axiom: F\n# end\n\n# really", "axiom: F\n# end\n\n# really\n"},
      {"axiom: F\n\n# end", "axiom: F\n\n# end\n"},
      // A comment on a continuation line goes above the statement.
      {"axiom: A(1,  # one\n  2)  # two", "# two\naxiom: A(1, 2)  # one\n"},
  };
  for (const Row& r : rows) {
    INFO("input:\n" << r.input);
    CHECK(fmt_source(r.input) == r.expected);
    CHECK(fmt_source(r.expected) == r.expected);
  }
  // An include is printed as written (fmt does not expand it).
  lsys::ParsedSource p = lsys::parse_source("test.lsys", "include   \"lib/x.lsys\"#c\n");
  CHECK(lsys::print(p.file, p.names) == "include \"lib/x.lsys\"  # c\n");
}

TEST_CASE("printer: print_expr, print_number and ASTs built directly") {
  using lsys::ast::Expr;
  // An AST built by hand (as the extractor does) with negative numbers.
  Expr neg = Expr::make_number(-2);
  Expr pow = Expr::make_binary("^", neg, Expr::make_number(2));
  CHECK(lsys::print_expr(pow) == "(-2)^2");
  CHECK(lsys::print_expr(Expr::make_binary("-", Expr::make_variable("a"), neg)) == "a - -2");
  CHECK(lsys::print_expr(Expr::make_binary("*", Expr::make_variable("a"), neg)) == "a*-2");
  CHECK(lsys::print_expr(Expr::make_binary("^", Expr::make_number(2), neg)) == "2^-2");
  Expr sum = Expr::make_binary("+", Expr::make_variable("a"), Expr::make_variable("b"));
  CHECK(lsys::print_expr(Expr::make_binary("*", sum, sum)) == "(a + b)*(a + b)");
  CHECK(lsys::print_expr(Expr::make_binary("-", sum, sum)) == "a + b - (a + b)");
  CHECK(lsys::print_expr(Expr::make_binary("+", sum, sum)) == "a + b + (a + b)");
  CHECK(lsys::print_number(0.1) == "0.1");
  CHECK(lsys::print_number(-2.5) == "-2.5");
  CHECK(lsys::print_number(1e-7) == "1e-07");
  CHECK(lsys::print_number(137.5) == "137.5");
  // What print_number writes reads back as the same double.
  for (double v : {0.1, 1.0 / 3, 2.0 / 3, 1e-7, 1e21, 123456789.125, 0.707, 94.74}) {
    std::string s = lsys::print_number(v);
    CHECK(std::strtod(s.c_str(), nullptr) == v);
    lsys::Compilation c = lsys::compile_source("test.lsys", "define x = " + s + "\naxiom: F(x)");
    REQUIRE(c.program.has_value());
    CHECK(c.program->axiom_params == std::vector<double>{v});
  }
  // print_statement and print_production on parsed bodies.
  lsys::ParsedSource p = lsys::parse_source("test.lsys", "A(x) : x>0 --> B(x-1) : 0.5\n");
  REQUIRE(p.file.statements.size() == 1);
  CHECK(lsys::print_statement(p.file.statements[0].body) == "A(x) : x > 0 --> B(x - 1) : 0.5");
  const auto& prod = std::get<lsys::ast::Production>(p.file.statements[0].body);
  CHECK(lsys::print_production(prod) == "A(x) : x > 0 --> B(x - 1) : 0.5");
}

TEST_CASE("printer: every example is already in canonical form") {
  for (const fs::path& path : examples()) {
    lsys::ParsedSource p = lsys::parse_file(path.string());
    REQUIRE_FALSE(p.diagnostics.has_errors());
    INFO(path.string());
    CHECK(lsys::print(p.file, p.names) == p.sources.file(0).text);
  }
}

TEST_CASE("backquoted module names: any name, written back quoted only where needed") {
  // cpfg's one-character modules that .lsys reads otherwise ('#' starts a comment there).
  const std::string source = "axiom: `#`(0.5) `F` `,` `?E`(1) # a comment\n`#`(w) --> `#`(w*2)\n";
  CHECK(fmt_source(source) == "axiom: `#`(0.5) F `,` `?E`(1)  # a comment\n`#`(w) --> `#`(w*2)\n");
  CHECK(fmt_source(fmt_source(source)) == fmt_source(source));
  CHECK(lsys::test::derive_text(source, 1) == "#(1) F , ?E(1)");
}
