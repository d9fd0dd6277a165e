// cpfg's files: fopen, fprintf, fscanf, fflush and fclose, with what each writes and reads
// worked out by hand.
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "cpfg_support.hpp"

namespace {

namespace fs = std::filesystem;

std::string contents(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// plant.l of `dir`, derived its length, writing into `out`.
lsys::derive::Result derive(const fs::path& dir, const std::string& source, const fs::path& out,
                            std::uint64_t max_modules = 0) {
  lsys::test::write_file(dir / "plant.l", source);
  lsys::Compilation c = lsys::compile_file((dir / "plant.l").string());
  INFO(lsys::test::diagnostics_text(c));
  REQUIRE(c.program.has_value());
  lsys::derive::Options o;
  o.steps = c.program->derivation_length;
  o.output_folder = out.string();
  o.max_modules = max_modules;
  return lsys::derive::derive(*c.program, o);
}

}  // namespace

TEST_CASE("fprintf writes into the output folder, fscanf reads beside the cpfg file") {
  const fs::path dir = lsys::test::fresh_dir("cpfg-files");
  fs::create_directories(dir / "out");
  lsys::test::write_file(dir / "data.txt", "3 4.5\n7\n");
  // fscanf reads "%d %f" (2 values), then "%f" (1), then meets the end (-1); each step
  // writes its A's parameter before rewriting it.
  derive(dir,
         "Lsystem: 1\nStart: {fp = fopen(\"log.txt\", \"w\"); fprintf(fp, \"start %d\\n\", 1);\n"
         "\tin = fopen(\"data.txt\", \"r\"); n = fscanf(in, \"%d %f\", &a, &b);\n"
         "\tm = fscanf(in, \"%f\", &c); e = fscanf(in, \"%f\", &d); fclose(in); fflush(fp);}\n"
         "End: {fprintf(fp, \"end %g %g %g %g %g %g\\n\", a, b, c, n, m, e); fclose(fp);\n"
         "\tfprintf(fp, \"after closing\");}\n"
         "derivation length: 2\nAxiom: A(0)\n"
         "A(x) : {fprintf(fp, \"x=%g\\n\", x);} 1 --> A(x+1)\nendlsystem\n",
         dir / "out");
  CHECK(contents(dir / "out" / "log.txt") == "start 1\nx=0\nx=1\nend 3 4.5 7 2 1 -1\n");
  fs::remove_all(dir);
}

TEST_CASE("a file that cannot be read opens as -1; one outside the output folder is an error") {
  const fs::path dir = lsys::test::fresh_dir("cpfg-files-errors");
  lsys::derive::Result r =
      derive(dir, "Lsystem: 1\nAxiom: A(fopen(\"missing.txt\", \"r\"))\nendlsystem\n", dir);
  std::ostringstream s;
  lsys::Compilation c = lsys::compile_file((dir / "plant.l").string());
  lsys::derive::write_text(s, *c.program, r.string);
  CHECK(s.str() == "A(-1)\n");
  CHECK_THROWS_WITH_AS(
      derive(dir, "Lsystem: 1\nStart: {f = fopen(\"../up.txt\", \"w\");}\nAxiom: A\nendlsystem\n",
             dir),
      doctest::Contains("fopen(\"../up.txt\", \"w\"): a file is written inside the output folder"),
      lsys::derive::DerivationError);
  // A derivation that fails leaves no file behind.
  CHECK_THROWS_AS(derive(dir,
                         "Lsystem: 1\nStart: {f = fopen(\"part.txt\", \"w\"); fprintf(f, \"x\");}\n"
                         "derivation length: 3\nAxiom: A\nA --> AA\nendlsystem\n",
                         dir, 3),
                  lsys::derive::DerivationError);
  CHECK(!fs::exists(dir / "part.txt"));
  fs::remove_all(dir);
}

TEST_CASE("fscanf reads into arrays' elements, each subscript taken when it is called") {
  const fs::path dir = lsys::test::fresh_dir("cpfg-files-arrays");
  lsys::test::write_file(dir / "data.txt", "1 2 3\n4 5 6\n");
  // Row i of the file into m[i][0..2]: m = {1, 2, 3; 4, 5, 6}; v[9] is clamped to v[1].
  const lsys::derive::Result r =
      derive(dir,
             "Lsystem: 1\nDefine: {array m[2][3], v[2];}\n"
             "Start: {f = fopen(\"data.txt\", \"r\"); i = 0;\n"
             "\twhile (i < 2) {fscanf(f, \"%f %f %f\", &m[i][0], &m[i][1], &m[i][2]); i = i + 1;}\n"
             "\tfclose(f); f = fopen(\"data.txt\", \"r\"); fscanf(f, \"%f\", &v[9]); fclose(f);}\n"
             "Axiom: A(m[0][0], m[0][2], m[1][0], m[1][2], v[0], v[1])\nendlsystem\n",
             dir);
  std::ostringstream s;
  lsys::Compilation c = lsys::compile_file((dir / "plant.l").string());
  lsys::derive::write_text(s, *c.program, r.string);
  CHECK(s.str() == "A(1, 3, 4, 6, 0, 1)\n");
  fs::remove_all(dir);
}

TEST_CASE("fscanf reads into variables, given by address; '&' is nowhere else") {
  const std::string head = "Lsystem: 1\nStart: {f = fopen(\"d.txt\", \"r\"); ";
  CHECK(lsys::test::first_error(head + "fscanf(f, \"%f\", x);}\nAxiom: A\nendlsystem\n") ==
        "2:50: fscanf reads into addresses of variables (&name, &a[i])");
  CHECK(lsys::test::first_error(head + "x = &y;}\nAxiom: A\nendlsystem\n") ==
        "2:38: '&' (an address) is only an argument of fscanf");
  CHECK(lsys::test::first_error("Lsystem: 1\nAxiom: A(fopen(\"d.txt\"))\nendlsystem\n") ==
        "2:10: fopen takes a file name and a mode, two strings");
}
