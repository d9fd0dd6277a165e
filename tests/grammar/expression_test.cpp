// The grammar's tokens and expressions (grammar/include/lsys/grammar/grammar.hpp) against
// LANGUAGE.md: names and numbers, precedence and associativity, functions, defines and
// tables, table-driven, through the rules themselves and the derived text of tiny programs.
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <fmt/format.h>
#include <tao/pegtl.hpp>

#include "lsys/compiler/compile.hpp"
#include "lsys/grammar/grammar.hpp"
#include "support.hpp"

namespace {

namespace g = lsys::grammar;
namespace pegtl = tao::pegtl;
using lsys::test::compile_ok;
using lsys::test::derive_text;

struct Row {
  const char* input;
  const char* expected;
};

// The value of a constant expression, as the derive text of the axiom `F(EXPR)`.
std::string value_of(const std::string& e) {
  return derive_text("axiom: F(" + e + ")", 0);
}

// True when `text` is exactly one `Rule` (and nothing else).
template <typename Rule>
bool whole(const std::string& text) {
  pegtl::memory_input in(text, "test");
  return pegtl::parse<pegtl::seq<Rule, pegtl::eof>>(in);
}

std::string derive_with(const std::string& source, const lsys::CompileOptions& options, int steps) {
  lsys::ir::Program p = compile_ok(source, options);
  lsys::derive::Options o;
  o.steps = steps < 0 ? p.derivation_length : static_cast<std::uint32_t>(steps);
  o.seed = p.seed;
  o.threads = 1;
  lsys::derive::Result r = lsys::derive::derive(p, o);
  std::ostringstream s;
  lsys::derive::write_text(s, p, r.string);
  std::string text = s.str();
  if (!text.empty() && text.back() == '\n') text.pop_back();
  return text;
}

}  // namespace

TEST_CASE("grammar: number and name tokens") {
  // number <- (digit+ ('.' digit*)? | '.' digit+) (('e' | 'E') ('+' | '-')? digit+)?
  for (const char* ok : {"12", "0", "0.5", ".5", "3.", "1e-3", "2E+2", "1e5", "1.25E-07", "007"}) {
    INFO(ok);
    CHECK(whole<g::number>(ok));
  }
  for (const char* bad : {".", "e3", "1e", "1e+", "-1", "1.2.3", "1 2", "", "+1", ".e1"}) {
    INFO(bad);
    CHECK_FALSE(whole<g::number>(bad));
  }
  // name <- letter (letter | digit | '_')*
  for (const char* ok : {"a", "F", "a_1", "Apex", "x2y", "l_"}) {
    INFO(ok);
    CHECK(whole<g::name>(ok));
  }
  for (const char* bad : {"_a", "1a", "", "a-b", "a b"}) {
    INFO(bad);
    CHECK_FALSE(whole<g::name>(bad));
  }
  // The arrow spellings, and '-' as a turtle symbol only where it does not start an arrow.
  for (const char* ok : {"-->", "->", "\xE2\x86\x92"}) CHECK(whole<g::arrow>(ok));
  CHECK(whole<g::symbol>("-"));
  CHECK_FALSE(whole<g::symbol>("->"));
  CHECK(whole<g::symbol>("@O"));
  CHECK(whole<g::symbol>("@Ab"));
  CHECK_FALSE(whole<g::symbol>("@"));
}

TEST_CASE("grammar: numbers fold to their values") {
  const Row rows[] = {
      {"12", "F(12)"},    {"0.5", "F(0.5)"},       {".5", "F(0.5)"},   {"1e-3", "F(0.001)"},
      {"2E+2", "F(200)"}, {"3.", "F(3)"},          {"1.5e1", "F(15)"}, {"2e0", "F(2)"},
      {"007", "F(7)"},    {"0.25E-1", "F(0.025)"},
  };
  for (const Row& r : rows) {
    INFO(r.input);
    CHECK(value_of(r.input) == r.expected);
  }
}

TEST_CASE("grammar: operator precedence and associativity") {
  // Each row is chosen so that a wrong precedence or associativity gives another value.
  const Row rows[] = {
      // ^ is right associative and binds tighter than unary minus.
      {"2^3^2", "F(512)"},  // 2^(3^2); (2^3)^2 would be 64
      {"(2^3)^2", "F(64)"},
      {"-2^2", "F(-4)"},  // -(2^2)
      {"(-2)^2", "F(4)"},
      {"2^-1", "F(0.5)"},  // the exponent may be a unary expression
      {"2*3^2", "F(18)"},  // 2*(3^2); (2*3)^2 would be 36
      // * / % over + -; all left associative.
      {"1+2*3", "F(7)"},
      {"(1+2)*3", "F(9)"},
      {"10-4-3", "F(3)"},    // (10-4)-3; 10-(4-3) would be 9
      {"100/10/5", "F(2)"},  // (100/10)/5; 100/(10/5) would be 50
      {"8/4*2", "F(4)"},     // (8/4)*2; 8/(4*2) would be 1
      {"2*3%4", "F(2)"},     // (2*3)%4; 2*(3%4) would be 6
      {"7%4", "F(3)"},
      {"-7%4", "F(-3)"},  // fmod keeps the sign of the dividend
      {"7.5%2", "F(1.5)"},
      {"-3+5", "F(2)"},  // (-3)+5; -(3+5) would be -8
      {"- -3", "F(3)"},
      {"2--3", "F(5)"},  // binary minus then unary minus
      // comparisons yield 1 or 0 and bind looser than + -.
      {"1<2", "F(1)"},
      {"2<1", "F(0)"},
      {"2<=2", "F(1)"},
      {"3<=2", "F(0)"},
      {"3>2", "F(1)"},
      {"2>3", "F(0)"},
      {"2>=2", "F(1)"},
      {"1>=2", "F(0)"},
      {"2==2", "F(1)"},
      {"2==3", "F(0)"},
      {"2!=3", "F(1)"},
      {"2!=2", "F(0)"},
      {"1+2<4", "F(1)"},   // (1+2)<4; 1+(2<4) would be 2
      {"1<2==1", "F(1)"},  // (1<2)==1; 1<(2==1) would be 0
      {"3>2>1", "F(0)"},   // (3>2)>1 = 1>1 = 0: left associative
      // && over ||, both yield 1 or 0, == over &&.
      {"2&&3", "F(1)"},
      {"0&&1", "F(0)"},
      {"0||5", "F(1)"},
      {"0||0", "F(0)"},
      {"2==2&&3", "F(1)"},  // (2==2)&&3; 2==(2&&3) would be 0
      {"1||0&&0", "F(1)"},  // 1||(0&&0); (1||0)&&0 would be 0
      {"0&&1||1", "F(1)"},  // (0&&1)||1; 0&&(1||1) would be 0
      // ?: is the loosest and right associative.
      {"1?2:0?3:4", "F(2)"},  // 1?2:(0?3:4); (1?2:0)?3:4 would be 3
      {"0?1:0?3:4", "F(4)"},
      {"0?1:1?3:4", "F(3)"},
      {"1||0?5:6", "F(5)"},  // (1||0)?5:6; 1||(0?5:6) would be 1
      {"1?2+3:4", "F(5)"},
      {"0 ? 1 : 2 ? 3 : 4", "F(3)"},
      // unary ! and - bind tighter than binary operators, looser than ^.
      {"!0", "F(1)"},
      {"!3", "F(0)"},
      {"!!5", "F(1)"},
      {"!-2", "F(0)"},
      {"!0+1", "F(2)"},  // (!0)+1; !(0+1) would be 0
      {"!0==1", "F(1)"},
      {"!2^0", "F(0)"},  // !(2^0) = !1
      {"-(2+3)*2", "F(-10)"},
      {" ( 1 + 2 ) * ( 3 ) ", "F(9)"},  // spaces anywhere between tokens
  };
  for (const Row& r : rows) {
    INFO(r.input);
    CHECK(value_of(r.input) == r.expected);
  }
}

TEST_CASE("grammar: every function, pi, and radians for the trigonometric functions") {
  const Row rows[] = {
      {"sin(pi/2)", "F(1)"},
      {"cos(0)", "F(1)"},
      {"cos(pi)", "F(-1)"},
      {"tan(0)", "F(0)"},
      {"asin(1)", "F(1.5707963267948966)"},  // pi/2
      {"acos(1)", "F(0)"},
      {"acos(-1)", "F(3.141592653589793)"},  // pi
      {"atan(1)", "F(0.7853981633974483)"},  // pi/4
      {"atan2(1, 1)", "F(0.7853981633974483)"},
      {"atan2(0, -1)", "F(3.141592653589793)"},
      {"atan2(-1, 0)", "F(-1.5707963267948966)"},  // atan2(y, x): y first
      {"sqrt(16)", "F(4)"},
      {"sqrt(2.25)", "F(1.5)"},
      {"exp(0)", "F(1)"},
      {"log(1)", "F(0)"},
      {"abs(-3)", "F(3)"},
      {"abs(2.5)", "F(2.5)"},
      {"floor(2.7)", "F(2)"},
      {"floor(-2.5)", "F(-3)"},
      {"ceil(2.1)", "F(3)"},
      {"ceil(-2.5)", "F(-2)"},
      {"min(3, 4)", "F(3)"},
      {"min(4, -3)", "F(-3)"},
      {"max(3, 4)", "F(4)"},
      {"clamp(5, 0, 2)", "F(2)"},
      {"clamp(-1, 0, 2)", "F(0)"},
      {"clamp(1, 0, 2)", "F(1)"},
      {"pi", "F(3.141592653589793)"},
      {"2*pi", "F(6.283185307179586)"},
      {"max(min(1, 2), sqrt(9))", "F(3)"},  // nested calls
      {"sqrt( 16 )", "F(4)"},
  };
  for (const Row& r : rows) {
    INFO(r.input);
    CHECK(value_of(r.input) == r.expected);
  }
  // The trigonometric functions take radians: sin(90) is sin of 90 radians, not 1.
  CHECK(value_of("sin(90)") == fmt::format("F({})", std::sin(90.0)));
  CHECK(value_of("sin(90)") != "F(1)");
  CHECK(value_of("exp(1)") == fmt::format("F({})", std::exp(1.0)));
  CHECK(value_of("log(10)") == fmt::format("F({})", std::log(10.0)));
}

TEST_CASE("grammar: defines, tables and table indexing") {
  CHECK(derive_text("define a = 2\ndefine b = a*3\naxiom: F(b) F(a)", 0) == "F(6)F(2)");
  CHECK(derive_text("define a_1 = 4\naxiom: F(a_1)", 0) == "F(4)");
  CHECK(derive_text("define T = [10, 20, 30]\naxiom: F(T[0]) F(T[2]) F(T[1+1]) F(T[ 1 ])", 0) ==
        "F(10)F(30)F(30)F(20)");
  // A table's entries may use earlier defines; an index may be any expression.
  CHECK(derive_text("define k = 2\ndefine T = [k, k*k, -k]\naxiom: F(T[k]) F(T[T[0]-1])", 0) ==
        "F(-2)F(4)");
  // A table indexed in a production, with a formal as the index.
  CHECK(derive_text("define T = [5, 6, 7]\naxiom: A(0) A(2)\nA(i) --> B(T[i])", 1) == "B(5)B(7)");
  // -D NAME=VALUE overrides a define, and defines that use it see the new value.
  lsys::CompileOptions o;
  o.defines = {{"a", 5}};
  CHECK(derive_with("define a = 2\ndefine b = a*3\naxiom: F(b)", o, 0) == "F(15)");
}
