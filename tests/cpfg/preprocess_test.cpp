// The cpfg front end's C preprocessor: macros with and without arguments, conditionals,
// includes, comments and splices, and its errors at their line and column. Each expected
// string is the axiom as the directives leave it, worked out by hand.
#include <string>

#include "cpfg/cpfg_support.hpp"

using lsys::test::cpfg_text;
using lsys::test::first_error;

namespace {

// An L-system whose axiom is `axiom`, after `directives`.
std::string with_axiom(const std::string& directives, const std::string& axiom) {
  return directives + "Lsystem: 1\nAxiom: " + axiom + "\nendlsystem\n";
}

}  // namespace

TEST_CASE("object-like and function-like macros expand where whole names are used") {
  const std::string d =
      "#define LEN 2\n#define W (LEN*3)\n#define BR(a, l) [+(a)F(l)]\n#define FF G\n";
  // FF as a whole name is the macro; inside FFA it is not a name of its own.
  CHECK(cpfg_text(with_axiom(d, "F(LEN)!(W)BR(30, LEN+1) FF FFA"), 0) == "F(2)!(6)[+(30)F(3)]GFFA");
  // A function-like macro's name without '(' is left alone; arguments may hold parentheses.
  CHECK(cpfg_text(with_axiom("#define f(x) F(x)\n", "f f((1+2)*3)"), 0) == "fF(9)");
}

TEST_CASE("#if, #ifdef, #ifndef, #elif, #else and #undef choose the lines read") {
  const std::string d =
      "#define A 2\n"
      "#if A == 2 && defined(A) && !defined B\n#define X 1\n#else\n#define X 0\n#endif\n"
      "#ifdef B\n#define Y 9\n#elif A * 3 > 5\n#define Y 7\n#else\n#define Y 8\n#endif\n"
      "#undef A\n#if !defined(A) && (1 << 3) == 8 && 7 / 2 == 3 && -7 % 3 == -1\n#define Z 8\n"
      "#endif\n";
  CHECK(cpfg_text(with_axiom(d, "F(X)F(Y)F(Z)"), 0) == "F(1)F(7)F(8)");
}

TEST_CASE("comments go, a backslash joins lines, and '#' not before a directive is a module") {
  const std::string source =
      "/* a comment\n   over two lines */\n#define N \\\n  3\n"
      "Lsystem: 1 // the label\nAxiom: #(0.8)F(N) /* inline */ !(2)\nendlsystem\n";
  CHECK(cpfg_text(source, 0) == "#(0.8)F(3)!(2)");
}

TEST_CASE("the command line's defines win over the file's") {
  lsys::CompileOptions o;
  o.defines = {{"N", 5}};
  CHECK(cpfg_text(with_axiom("#define N 3\n", "F(N)"), 0, false, o) == "F(5)");
  lsys::Compilation c = lsys::test::compile_cpfg(with_axiom("", "F"), o);
  CHECK(c.unknown_defines == std::vector<std::string>{"N"});
}

TEST_CASE("#include reads a file beside the including one") {
  const auto dir = lsys::test::fresh_dir("cpfg-include");
  lsys::test::write_file(dir / "sizes.h", "#define LEN 4\n#include \"more.h\"\n");
  lsys::test::write_file(dir / "more.h", "#define WID 0.5\n");
  lsys::test::write_file(dir / "plant.l", with_axiom("#include \"sizes.h\"\n", "F(LEN)!(WID)"));
  lsys::Compilation c = lsys::compile_file((dir / "plant.l").string());
  REQUIRE(c.program.has_value());
  CHECK(c.program->axiom_params == std::vector<double>{4, 0.5});
  lsys::test::write_file(dir / "self.l", "#include \"self.l\"\n");
  lsys::Compilation loop = lsys::compile_file((dir / "self.l").string());
  REQUIRE(!loop.diagnostics.all().empty());
  CHECK(loop.diagnostics.all().front().message.find("nest more than 64 deep") != std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("preprocessor errors name their line and column") {
  CHECK(first_error("#define F(x) x\nLsystem: 1\nAxiom: F(1, 2)\nendlsystem\n") ==
        "3:8: macro 'F' takes 1 argument, given 2");
  CHECK(first_error("#if 1\nLsystem: 1\n") == "1:1: this conditional has no '#endif'");
  CHECK(first_error("#endif\n") == "1:1: #endif without #if");
  CHECK(first_error("  #frobnicate\n") == "1:3: unknown preprocessor directive '#frobnicate'");
  CHECK(first_error("#error stop here\n") == "1:1: #error stop here");
  CHECK(first_error("/* open\nLsystem: 1\n") == "1:1: this comment has no closing '*/'");
  CHECK(first_error("#if 1.5\n#endif\n") ==
        "1:1: #if: '1.5' is not an integer (only integers can be tested)");
}

TEST_CASE("a macro that names itself expands once") {
  // R+1, whose R is then a variable of cpfg's, 0 as cpfg reads a name never assigned.
  CHECK(cpfg_text(with_axiom("#define R R+1\n", "F(R)"), 0) == "F(1)");
}
