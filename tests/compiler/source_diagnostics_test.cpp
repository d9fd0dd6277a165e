// The diagnostics of whole files: their rendering and order, every error of a file at once,
// includes, -D names, nesting and length limits, long lines and odd bytes; each with the exact
// position, length and message worked out from the source text (expected_diagnostics.hpp).
#include <filesystem>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "expected_diagnostics.hpp"

using namespace lsys::test;

TEST_CASE("diagnostics: rendering keeps tabs under the caret and sorts by position") {
  const Expected e{"\tdefine x = (1 2)", 1, 16, 1, "expected ')', found '2'"};
  check_only(e);
  Compilation c = lsys::compile_source("test.lsys", e.source);
  CHECK(lsys::test::diagnostics_text(c) ==
        "test.lsys:1:16: error: expected ')', found '2'\n"
        "  \tdefine x = (1 2)\n"
        "  \t              ^\n");
  // A token longer than one character is underlined.
  Compilation f = lsys::compile_source("test.lsys", "axiom: F(foo(1))");
  CHECK(lsys::test::diagnostics_text(f) ==
        "test.lsys:1:10: error: unknown function 'foo'\n"
        "  axiom: F(foo(1))\n"
        "           ^~~\n");
}

TEST_CASE("diagnostics: every error of a file is reported") {
  SUBCASE("three syntax errors on three lines") {
    const std::string source = "axiom: F\ndefine x = (1 2)\nA B\nlsystem: (3)\n";
    Compilation c = lsys::compile_source("test.lsys", source);
    REQUIRE(c.diagnostics.all().size() == 3);
    CHECK(c.diagnostics.error_count() == 3);
    CHECK_FALSE(c.program.has_value());
    check_diagnostic(c, c.diagnostics.all()[0],
                     {source.c_str(), 2, 15, 1, "expected ')', found '2'"});
    check_diagnostic(c, c.diagnostics.all()[1],
                     {source.c_str(), 3, 4, 0, "expected '-->', found the end of the statement"});
    check_diagnostic(c, c.diagnostics.all()[2],
                     {source.c_str(), 4, 10, 1, "expected a name or a number, found '('"});
  }
  SUBCASE("three semantic errors of three passes, rendered in line order") {
    const std::string source = "axiom: A(1)\nA(x) --> B(y)\nB(z) --> C(foo(z))\nC(w) --> A(w, w)\n";
    Compilation c = lsys::compile_source("test.lsys", source);
    REQUIRE(c.diagnostics.all().size() == 3);
    CHECK_FALSE(c.program.has_value());
    // The modules pass runs before the names pass: the arity error comes first in all().
    check_diagnostic(
        c, c.diagnostics.all()[0],
        {source.c_str(), 4, 10, 1, "module 'A' has 1 parameter (first used at line 1), found 2"});
    check_diagnostic(c, c.diagnostics.all()[1], {source.c_str(), 2, 12, 1, "unknown name 'y'"});
    check_diagnostic(c, c.diagnostics.all()[2],
                     {source.c_str(), 3, 12, 3, "unknown function 'foo'"});
    CHECK(lsys::test::diagnostics_text(c) ==
          "test.lsys:2:12: error: unknown name 'y'\n"
          "  A(x) --> B(y)\n"
          "             ^\n"
          "test.lsys:3:12: error: unknown function 'foo'\n"
          "  B(z) --> C(foo(z))\n"
          "             ^~~\n"
          "test.lsys:4:10: error: module 'A' has 1 parameter (first used at line 1), found 2\n"
          "  C(w) --> A(w, w)\n"
          "           ^\n");
  }
  SUBCASE("the checks run past syntax errors") {
    const std::string source = "axiom: F(q)\ndefine x = (1 2)\nA --> B(min(1))\n";
    Compilation c = lsys::compile_source("test.lsys", source);
    REQUIRE(c.diagnostics.all().size() == 3);
    CHECK_FALSE(c.program.has_value());
    CHECK(lsys::test::diagnostics_text(c) ==
          "test.lsys:1:10: error: unknown name 'q' in the axiom\n"
          "  axiom: F(q)\n"
          "           ^\n"
          "test.lsys:2:15: error: expected ')', found '2'\n"
          "  define x = (1 2)\n"
          "                ^\n"
          "test.lsys:3:9: error: 'min' takes 2 arguments, found 1\n"
          "  A --> B(min(1))\n"
          "          ^~~\n");
  }
  SUBCASE("settings, names and a warning together") {
    const std::string source =
        "define a = 1\ndefine a = 2\naxiom: F(q)\nX --> Y(sin(1, 2))\nX --> Z : 0.5\n";
    Compilation c = lsys::compile_source("test.lsys", source);
    CHECK(c.diagnostics.error_count() == 3);
    REQUIRE(c.diagnostics.all().size() == 4);
    std::vector<std::string> text = split_lines(lsys::test::diagnostics_text(c));
    REQUIRE(text.size() == 12);
    CHECK(text[0] == "test.lsys:2:8: error: duplicate define 'a' (first defined at line 1)");
    CHECK(text[3] == "test.lsys:3:10: error: unknown name 'q' in the axiom");
    CHECK(text[6] == "test.lsys:4:9: error: 'sin' takes 1 argument, found 2");
    CHECK(text[9] ==
          "test.lsys:5:1: warning: the probabilities of these productions sum to 0.5, not 1");
  }
}

// ---------------------------------------------------------------------------------------
TEST_CASE("diagnostics: includes") {
  std::filesystem::path dir = lsys::test::fresh_dir("diagnostics-include");
  SUBCASE("a missing include") {
    const std::string source = "axiom: F\ninclude \"no-such-file-4711.lsys\"";
    check_only(
        {source.c_str(), 2, 10, 22, "cannot find the included file 'no-such-file-4711.lsys'"});
    lsys::test::write_file(dir / "main.lsys", "include \"missing.lsys\"\naxiom: F\n");
    Compilation c = lsys::compile_file((dir / "main.lsys").string());
    REQUIRE(c.diagnostics.all().size() == 1);
    check_diagnostic(
        c, c.diagnostics.all()[0],
        {"include \"missing.lsys\"", 1, 10, 12, "cannot find the included file 'missing.lsys'"},
        (dir / "main.lsys").string());
    CHECK_FALSE(c.program.has_value());
  }
  SUBCASE("a cycle of two files") {
    lsys::test::write_file(dir / "a.lsys", "include \"b.lsys\"\naxiom: F\n");
    lsys::test::write_file(dir / "b.lsys", "# b\ninclude \"a.lsys\"\n");
    Compilation c = lsys::compile_file((dir / "a.lsys").string());
    REQUIRE(c.diagnostics.all().size() == 1);
    const Diagnostic& d = c.diagnostics.all()[0];
    // Reported where the cycle closes: line 2 of b.lsys, at the path.
    CHECK(c.sources.file(d.span.file).path == (dir / "b.lsys").string());
    check_diagnostic(
        c, d, {"# b\ninclude \"a.lsys\"", 2, 10, 6, "include cycle: a.lsys -> b.lsys -> a.lsys"},
        (dir / "b.lsys").string());
    CHECK_FALSE(c.program.has_value());
  }
  SUBCASE("a cycle of three files, and a file that includes itself") {
    lsys::test::write_file(dir / "a.lsys", "include \"b.lsys\"\naxiom: F\n");
    lsys::test::write_file(dir / "b.lsys", "include \"c.lsys\"\n");
    lsys::test::write_file(dir / "c.lsys", "define k = 1\ninclude \"a.lsys\"\n");
    Compilation c = lsys::compile_file((dir / "a.lsys").string());
    REQUIRE(c.diagnostics.all().size() == 1);
    CHECK(c.diagnostics.all()[0].message == "include cycle: a.lsys -> b.lsys -> c.lsys -> a.lsys");
    CHECK(c.diagnostics.all()[0].span.line == 2);
    lsys::test::write_file(dir / "self.lsys", "axiom: F\ninclude \"self.lsys\"\n");
    Compilation s = lsys::compile_file((dir / "self.lsys").string());
    REQUIRE(s.diagnostics.all().size() == 1);
    CHECK(s.diagnostics.all()[0].message == "include cycle: self.lsys -> self.lsys");
  }
  SUBCASE("a file included twice (no cycle) is read once") {
    lsys::test::write_file(dir / "d.lsys", "define k = 2\n");
    lsys::test::write_file(dir / "b.lsys", "include \"d.lsys\"\n");
    lsys::test::write_file(dir / "c.lsys", "include \"d.lsys\"\n");
    lsys::test::write_file(dir / "a.lsys", "include \"b.lsys\"\ninclude \"c.lsys\"\naxiom: F(k)\n");
    Compilation c = lsys::compile_file((dir / "a.lsys").string());
    INFO(lsys::test::diagnostics_text(c));
    CHECK(c.diagnostics.all().empty());
    REQUIRE(c.program.has_value());
    CHECK(c.program->axiom_params == std::vector<double>{2});
  }
  SUBCASE("an error inside an included file names that file") {
    lsys::test::write_file(dir / "bad.lsys", "define x = (1 2)\n");
    lsys::test::write_file(dir / "a.lsys", "include \"bad.lsys\"\naxiom: F\n");
    Compilation c = lsys::compile_file((dir / "a.lsys").string());
    REQUIRE(c.diagnostics.all().size() == 1);
    check_diagnostic(c, c.diagnostics.all()[0],
                     {"define x = (1 2)", 1, 15, 1, "expected ')', found '2'"},
                     (dir / "bad.lsys").string());
  }
  std::filesystem::remove_all(dir);
}

TEST_CASE("diagnostics: -D names") {
  // A -D name the file does not define lands in unknown_defines; there is no program.
  lsys::CompileOptions o;
  o.defines = {{"a", 2}, {"nope", 1}};
  Compilation c = lsys::compile_source("test.lsys", "define a = 1\naxiom: F(a)", o);
  CHECK(c.diagnostics.all().empty());
  CHECK(c.unknown_defines == std::vector<std::string>{"nope"});
  CHECK_FALSE(c.program.has_value());
  // Known -D names override; nothing is unknown.
  lsys::CompileOptions known;
  known.defines = {{"a", 2}};
  Compilation k = lsys::compile_source("test.lsys", "define a = 1\naxiom: F(a)", known);
  CHECK(k.unknown_defines.empty());
  REQUIRE(k.program.has_value());
  CHECK(k.program->axiom_params == std::vector<double>{2});
  // A table cannot be set with -D.
  lsys::CompileOptions table;
  table.defines = {{"T", 3}};
  check_only({"define T = [1]\naxiom: F", 1, 8, 1, "'T' is a table and cannot be set with -D"},
             table);
}

TEST_CASE("diagnostics: deep nesting and long expressions are errors, not stack overflows") {
  auto first_error = [](const std::string& source) {
    Compilation c = lsys::compile_source("test.lsys", source);
    REQUIRE(c.diagnostics.has_errors());
    return c.diagnostics.all().front().message;
  };
  std::string parens =
      "axiom: F(" + std::string(100000, '(') + "1" + std::string(100000, ')') + ")";
  CHECK(first_error(parens) == "nested too deeply");
  std::string minus = "axiom: F(" + std::string(100000, '-') + "1)";
  CHECK(first_error(minus) == "nested too deeply");
  std::string power = "axiom: F(";
  for (int i = 0; i < 50000; ++i) power += "2^";
  CHECK(first_error(power + "1)") == "nested too deeply");
  std::string sum = "axiom: F(1";
  for (int i = 0; i < 100000; ++i) sum += "+1";
  CHECK(first_error(sum + ")") ==
        "expression too long or nested too deeply (more than 1000 levels)");
  // Ordinary depths are fine.
  std::string fine = "axiom: F(" + std::string(40, '(') + "1" + std::string(40, ')') + ")";
  for (int i = 0; i < 500; ++i) fine += " G(1+" + std::to_string(i) + ")";
  CHECK(lsys::compile_source("test.lsys", fine).program.has_value());
}

TEST_CASE("diagnostics: a long line is shown as a window around the column") {
  // "axiom:" + 300 x " F" + " )": the ')' is at column 6 + 600 + 2 = 608.
  std::string text = "axiom:";
  for (int i = 0; i < 300; ++i) text += " F";
  text += " )\n";
  Compilation c = lsys::compile_source("long.lsys", text);
  REQUIRE(c.diagnostics.all().size() == 1);
  const Diagnostic& d = c.diagnostics.all().front();
  CHECK(d.span.column == 608);
  std::vector<std::string> r = split_lines(lsys::format_diagnostic(d, c.sources));
  REQUIRE(r.size() == 3);
  // 40 characters before the column, then the ')' and the end of the line.
  CHECK(r[1] == "  ..." + text.substr(607 - 40, 41));
  CHECK(r[2] == std::string(2 + 3 + 40, ' ') + "^");
}

TEST_CASE("diagnostics: a NUL byte is one error, and control bytes are shown as '?'") {
  const std::string text(
      "axiom: F\nF --> \x01"
      "F\x00\x02\n",
      20);
  Compilation c = lsys::compile_source("binary.lsys", text);
  REQUIRE(c.diagnostics.all().size() == 1);
  const Diagnostic& d = c.diagnostics.all().front();
  CHECK(d.message == "a NUL byte: this is a binary file, not .lsys text");
  CHECK(d.span.line == 2);
  CHECK(d.span.column == 9);
  std::vector<std::string> r = split_lines(lsys::format_diagnostic(d, c.sources));
  REQUIRE(r.size() == 3);
  CHECK(r[1] == "  F --> ?F??");
  CHECK(r[2] == "          ^");
}
