// Derivation features: parametric, conditional, first match, identity, tables, cut,
// decomposition, interpretation (and where it takes each module), the environment's hook,
// limits, thread identity.
#include <algorithm>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "support.hpp"

using lsys::test::compile_ok;
using lsys::test::derive_text;

namespace {

// The message of the DerivationError that deriving p with o throws; "" when it throws none.
std::string derivation_error(const lsys::ir::Program& p, const lsys::derive::Options& o) {
  try {
    lsys::derive::derive(p, o);
  } catch (const lsys::derive::DerivationError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("identity copies modules without productions") {
  CHECK(derive_text("axiom: A B(1) +(2)\nA --> C\n", 1) == "CB(1)+(2)");
  CHECK(derive_text("axiom: A\n", 5) == "A");
}

TEST_CASE("parallel rewriting uses the string of the previous step") {
  // a --> b and b --> ab: b, ab, bab, abbab, bababbab (Fibonacci lengths 1 2 3 5 8).
  CHECK(derive_text("axiom: a\na --> b\nb --> ab\n", 5) == "bababbab");
}

TEST_CASE("parametric productions evaluate successor expressions over formals and defines") {
  const char* src =
      "define r = 0.5\n"
      "axiom: A(1, 10)\n"
      "A(l, w) --> F(l) A(l*r, w - 1)\n";
  CHECK(derive_text(src, 2) == "F(1)F(0.5)A(0.25, 8)");
}

TEST_CASE("conditions choose the first production whose condition holds, in source order") {
  const char* src =
      "axiom: A(0) A(5) A(10)\n"
      "A(x) : x < 3 --> L\n"
      "A(x) : x < 8 --> M\n"
      "A(x) --> H\n";
  CHECK(derive_text(src, 1) == "LMH");
  // The first match wins even when a later production would also apply.
  CHECK(derive_text("axiom: A(1)\nA(x) --> B\nA(x) : x > 0 --> C\n", 1) == "B");
}

TEST_CASE("a module's arity is part of its identity") {
  CHECK(derive_text("axiom: F F(2)\nF --> G\n", 1) == "GF(2)");
  CHECK(derive_text("axiom: F F(2)\nF(x) --> G(x+1)\n", 1) == "FG(3)");
}

TEST_CASE("constant tables are indexed in successors") {
  const char* src =
      "define T = [10, 20, 30]\n"
      "axiom: A(0)\n"
      "A(i) : i < 3 --> F(T[i]) A(i+1)\n";
  CHECK(derive_text(src, 4) == "F(10)F(20)F(30)A(3)");
}

TEST_CASE("a table index out of range at run time is an error naming the step and production") {
  lsys::ir::Program p = compile_ok("define T = [1, 2]\naxiom: A(0)\nA(i) --> F(T[i]) A(i+1)\n");
  lsys::derive::Options o;
  o.steps = 3;
  o.threads = 1;
  const std::string m = derivation_error(p, o);
  CHECK(m.find("derivation step 3") != std::string::npos);
  CHECK(m.find("line 3") != std::string::npos);
  CHECK(m.find("index 2 is out of range of table 'T' (2 entries)") != std::string::npos);
}

TEST_CASE("a parameter that is not finite is an error naming the step, module and position") {
  // x doubles from 1e300: 2^k 1e300 passes the largest double (1.8e308) at k = 28, in step
  // 28, whose string is 28 F, A, 27 B: A is at position 28. B(x - x) is 0 until x is
  // infinite, and A comes first. Positions count from 0, as the turtle's do. The error is
  // the same on any number of threads.
  lsys::ir::Program p = compile_ok("axiom: A(1e300)\nA(x) --> F A(x * 2) B(x - x)\n");
  for (unsigned threads : {1u, 2u, 4u}) {
    lsys::derive::Options o;
    o.steps = 40;
    o.threads = threads;
    CHECK(derivation_error(p, o) ==
          "derivation step 28: the production at line 2 gives module A at position 28 of the "
          "string a parameter that is not finite (inf)");
  }
  // 0/0 through the general expression machine, in a context-sensitive production.
  lsys::ir::Program q = compile_ok("axiom: B(0) A(0)\nB(y) < A(x) --> A(sin(x) / y)\n");
  lsys::derive::Options o;
  o.steps = 1;
  CHECK(derivation_error(q, o).find("module A at position 1 of the string a parameter that is "
                                    "not finite (") != std::string::npos);
}

TEST_CASE("an empty successor erases the module") {
  CHECK(derive_text("axiom: A B A\nA -->\n", 1) == "B");
}

TEST_CASE("cut erases the rest of the current branch") {
  CHECK(derive_text("axiom: F[A F[G]F]F\nA --> %\n", 1) == "F[]F");
  CHECK(derive_text("axiom: F A F[G]F\nA --> %\n", 1) == "F");
  CHECK(derive_text("axiom: F[F[A G]G]H\nA --> B %\n", 1) == "F[F[B]G]H");
}

TEST_CASE("decomposition rules apply after each step, up to their maximum depth") {
  const char* src =
      "axiom: A\n"
      "A --> B\n"
      "decomposition:\n"
      "maximum depth: 3\n"
      "B --> C\n"
      "C --> D\n"
      "D --> E\n"
      "E --> X\n";
  // After the step: B; decomposed B -> C -> D -> E (depth 3); X is never reached.
  CHECK(derive_text(src, 1) == "E");
  CHECK(derive_text("axiom: A\nA --> A B\ndecomposition:\nB --> F F\n", 2) == "AFFFF");
}

TEST_CASE("interpretation rules apply to the derived string, not to the derivation") {
  const char* src =
      "axiom: A\n"
      "A --> A B\n"
      "interpretation:\n"
      "maximum depth: 2\n"
      "B --> F C\n"
      "C --> G\n";
  lsys::ir::Program p = compile_ok(src);
  lsys::derive::Options o;
  o.steps = 2;
  lsys::derive::Result r = lsys::derive::derive(p, o);
  std::ostringstream plain, interpreted;
  lsys::derive::write_text(plain, p, r.string);
  lsys::derive::write_text(interpreted, p, lsys::derive::interpret(p, r.string, o));
  CHECK(plain.str() == "ABB\n");
  CHECK(interpreted.str() == "AFGFG\n");
}

TEST_CASE("interpret follows modules: where each one's interpretation starts") {
  // A reads as F F (two modules), B as '[ ]' Y once '%' has cut X, C as G: the marks of A,
  // B, C and the end go to 0, 2, 5 and 6. The third pass rewrites nothing and keeps them.
  lsys::ir::Program p = compile_ok(
      "axiom: A B C\ninterpretation:\nmaximum depth: 3\nA --> D D\nD --> F\nB --> [ % X ] Y\n"
      "C --> G\n");
  lsys::derive::Options o;
  lsys::derive::Result r = lsys::derive::derive(p, o);
  std::vector<std::uint64_t> marks = {0, 1, 2, 3};
  std::ostringstream text;
  lsys::derive::write_text(text, p, lsys::derive::interpret(p, r.string, o, marks));
  CHECK(text.str() == "FF[]YG\n");
  CHECK(marks == std::vector<std::uint64_t>{0, 2, 5, 6});
}

TEST_CASE("the environment sees each string after decomposition, and the next step reads it") {
  // The environment sets A's parameter to 10 times the steps made: step k reads 10 (k - 1)
  // and writes A(10 (k - 1) + 1) B, whose B decomposes to C before the environment sees it.
  lsys::ir::Program p = compile_ok("axiom: A(0)\nA(x) --> A(x + 1) B\ndecomposition:\nB --> C\n");
  lsys::derive::Options o;
  o.steps = 3;
  std::vector<std::string> seen;
  o.environment = [&](lsys::derive::String& s, std::uint32_t made) {
    std::ostringstream text;
    lsys::derive::write_text(text, p, s);
    seen.push_back(text.str());
    s.as<std::uint8_t>()->params[0] = 10.0 * made;
  };
  std::ostringstream last;
  lsys::derive::write_text(last, p, lsys::derive::derive(p, o).string);
  CHECK(seen == std::vector<std::string>{"A(0)\n", "A(1)C\n", "A(11)CC\n", "A(21)CCC\n"});
  CHECK(last.str() == "A(30)CCC\n");
}

TEST_CASE("the module limit stops a derivation with an error naming the step") {
  lsys::ir::Program p = compile_ok("axiom: F\nF --> FF\n");
  lsys::derive::Options o;
  o.steps = 20;
  o.max_modules = 1000;
  // 2^10 = 1024 > 1000: step 10 is the first over the limit.
  CHECK(derivation_error(p, o).find("derivation step 10 would make 1024 modules, over the "
                                    "limit of 1000") != std::string::npos);
}

TEST_CASE("statistics count modules, steps and the bytes of both strings") {
  lsys::ir::Program p = compile_ok("axiom: F\nF --> FF\n");
  lsys::derive::Options o;
  o.steps = 16;
  o.threads = 1;
  lsys::derive::Result r = lsys::derive::derive(p, o);
  CHECK(r.stats.modules == 65536);
  CHECK(r.stats.steps == 16);
  // One byte a module for the last string, plus half as much for the one before it.
  CHECK(r.stats.peak_bytes >= 65536 + 32768);
  CHECK(r.stats.peak_bytes <= 65536 + 32768 + 1024);
}

TEST_CASE("the output is identical for 1 and N threads") {
  const char* honda =
      "define r1 = 0.9\ndefine r2 = 0.6\ndefine a0 = 45\ndefine a2 = 45\ndefine d = 137.5\n"
      "define wr = 0.707\naxiom: A(1, 10)\n"
      "A(l, w) --> !(w) F(l) [ &(a0) B(l*r2, w*wr) ] /(d) A(l*r1, w*wr)\n"
      "B(l, w) --> !(w) F(l) [ -(a2) $ C(l*r2, w*wr) ] C(l*r1, w*wr)\n"
      "C(l, w) --> !(w) F(l) [ +(a2) $ B(l*r2, w*wr) ] B(l*r1, w*wr)\n";
  std::string one = derive_text(honda, 15, 1);
  CHECK(one.size() > 100000);
  CHECK(derive_text(honda, 15, 2) == one);
  CHECK(derive_text(honda, 15, 3) == one);
  CHECK(derive_text(honda, 15, 7) == one);
}

namespace {

// The D0L string after `steps` rewritings of `axiom` by `rules` (module to successor, every
// module one character), by plain string building.
std::string rewrite_d0l(std::string s, const std::vector<std::pair<char, std::string>>& rules,
                        int steps) {
  for (int k = 0; k < steps; ++k) {
    std::string next;
    for (char c : s) {
      auto r =
          std::find_if(rules.begin(), rules.end(), [&](const auto& x) { return x.first == c; });
      next += r == rules.end() ? std::string(1, c) : r->second;
    }
    s = std::move(next);
  }
  return s;
}

}  // namespace

TEST_CASE("D0L successors of every length, across chunks, on any number of threads") {
  // Successors of 0, 1, 33 and 70 modules: none, less than one block, one module past a
  // block of 32, and three blocks; B and F are copied as they are.
  const std::string a33 = "F[+A]" + std::string(26, 'F') + "A-C", c70(70, 'B');
  const std::vector<std::pair<char, std::string>> rules = {
      {'A', a33}, {'B', "F"}, {'C', c70}, {'D', ""}};
  const std::string src = "axiom: A D C\nA --> " + a33 + "\nB --> F\nC --> " + c70 + "\nD -->\n";
  const std::string expected = rewrite_d0l("ADC", rules, 10);
  REQUIRE(expected.size() > 50000);  // the last step reads chunks of 16384 modules
  for (unsigned threads : {1u, 2u, 3u, 7u}) CHECK(derive_text(src, 10, threads) == expected);
  // An alphabet of more than 256 modules (two bytes a module): blocks of 16 modules.
  std::string declared = "module ";
  for (int i = 0; i < 300; ++i) declared += fmt::format("{}M{}", i ? ", " : "", i);
  const std::string wide = declared + "\n" + src;
  for (unsigned threads : {1u, 2u}) CHECK(derive_text(wide, 10, threads) == expected);
}

TEST_CASE("derivation length and seed come from the file unless overridden") {
  lsys::CompileOptions o;
  o.derivation_length = 3;
  o.seed = 9;
  o.defines = {{"x", 4}};
  lsys::ir::Program p = compile_ok("derivation length: 7\nseed: 2\ndefine x = 1\naxiom: F(x)\n", o);
  CHECK(p.derivation_length == 3);
  CHECK(p.seed == 9);
  CHECK(p.axiom_params.at(0) == 4);
  lsys::ir::Program q = compile_ok("derivation length: 7\nseed: 2\naxiom: F\n");
  CHECK(q.derivation_length == 7);
  CHECK(q.seed == 2);
}

TEST_CASE("constant folding short-circuits && || and ?: as the evaluator does") {
  // The right operands would index out of range; they are never evaluated.
  const char* src =
      "define T = [7]\n"
      "axiom: F(0 && T[5]) F(1 || T[5]) F(1 ? T[0] : T[9]) A(3)\n"
      "A(i) --> G(i > 5 && T[i]) G(i < 5 || T[i]) G(i < 5 ? T[0] : T[i])\n";
  CHECK(derive_text(src, 1) == "F(0)F(1)F(7)G(0)G(1)G(7)");
}
