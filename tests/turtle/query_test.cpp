// Query modules (?P ?H ?L ?U): the answers the turtle writes into them, each worked out by
// hand from the conventions of turtle.hpp (start at the origin, H = +Z, L = -X, U = -Y), in
// branches, after tropism and interpretation rules; productions that read them and prune;
// determinism for any thread count.
#include <cmath>
#include <sstream>
#include <vector>

#include "lsys/grow/grow.hpp"
#include "lsys/turtle/query.hpp"
#include "support.hpp"

namespace {

using lsys::geom::Vec3;

lsys::grow::Options options_for(const lsys::ir::Program& p, int steps, unsigned threads = 1) {
  lsys::grow::Options o;
  o.derive.steps = steps < 0 ? p.derivation_length : static_cast<std::uint32_t>(steps);
  o.derive.seed = p.seed;
  o.derive.threads = threads;
  return o;
}

// The string after `steps` steps with its queries answered, as `lsys derive` prints it.
std::string answered(const std::string& source, int steps = -1, unsigned threads = 1) {
  lsys::ir::Program p = lsys::test::compile_ok(source);
  std::ostringstream s;
  lsys::derive::write_text(s, p, lsys::grow::derive(p, options_for(p, steps, threads)).string);
  std::string text = s.str();
  text.pop_back();
  return text;
}

// The answers of every query module of the string after `steps` steps, in string order.
std::vector<Vec3> answers(const std::string& source, int steps = -1) {
  lsys::ir::Program p = lsys::test::compile_ok(source);
  std::vector<Vec3> out;
  lsys::grow::derive(p, options_for(p, steps))
      .string.for_each(p, [&](lsys::ir::SymbolId sym, const double* args) {
        if (p.symbols[sym].name[0] == '?') out.emplace_back(args[0], args[1], args[2]);
      });
  return out;
}

bool near(const Vec3& a, const Vec3& b) {
  return (a - b).norm() < 1e-9;
}

std::size_t count(const std::string& text, char c) {
  std::size_t n = 0;
  for (char x : text) n += x == c;
  return n;
}

}  // namespace

TEST_CASE("query: ?P is the position after the modules before it") {
  // F(2) climbs to (0, 0, 2); +(90) turns H toward L = -X; F(1) steps to (-1, 0, 2).
  std::vector<Vec3> a = answers("axiom: ?P(7, 7, 7) F(2) +(90) F(1) ?P(0, 0, 0)\n");
  REQUIRE(a.size() == 2);
  CHECK(near(a[0], Vec3(0, 0, 0)));
  CHECK(near(a[1], Vec3(-1, 0, 2)));
  // f moves as F does, and G like F.
  CHECK(near(answers("axiom: f(3) -(90) G(2) ?P(0, 0, 0)\n").at(0), Vec3(2, 0, 3)));
}

TEST_CASE("query: ?H ?L ?U are the frame after a turn, a pitch and a roll") {
  // +(90): H = old L = (-1, 0, 0), L = -old H = (0, 0, -1), U stays (0, -1, 0).
  // \(90) rolls L toward U: L = old U = (0, -1, 0), U = -old L = (0, 0, 1).
  std::vector<Vec3> a = answers("axiom: +(90) \\(90) ?H(0, 0, 0) ?L(0, 0, 0) ?U(0, 0, 0)\n");
  REQUIRE(a.size() == 3);
  CHECK(near(a[0], Vec3(-1, 0, 0)));
  CHECK(near(a[1], Vec3(0, -1, 0)));
  CHECK(near(a[2], Vec3(0, 0, 1)));
  CHECK(near(a[0].cross(a[1]), a[2]));
  // &(90) pitches H toward -U: H = (0, 1, 0), U = old H = (0, 0, 1); L stays (-1, 0, 0).
  std::vector<Vec3> b = answers("axiom: &(90) ?H(0, 0, 0) ?L(0, 0, 0) ?U(0, 0, 0)\n");
  REQUIRE(b.size() == 3);
  CHECK(near(b[0], Vec3(0, 1, 0)));
  CHECK(near(b[1], Vec3(-1, 0, 0)));
  CHECK(near(b[2], Vec3(0, 0, 1)));
  // Before anything, the initial frame.
  std::vector<Vec3> c = answers("axiom: ?H(1, 1, 1) ?L(1, 1, 1) ?U(1, 1, 1)\n");
  CHECK(near(c.at(0), Vec3(0, 0, 1)));
  CHECK(near(c.at(1), Vec3(-1, 0, 0)));
  CHECK(near(c.at(2), Vec3(0, -1, 0)));
}

TEST_CASE("query: inside a branch the branch's state, after it the state restored") {
  // In the branch: (0, 0, 1) then one step along -X. After ']': back at (0, 0, 1), heading up.
  std::vector<Vec3> a =
      answers("axiom: F(1) [ +(90) F(1) ?P(0, 0, 0) ?H(0, 0, 0) ] F(1) ?P(0, 0, 0) ?H(0, 0, 0)\n");
  REQUIRE(a.size() == 4);
  CHECK(near(a[0], Vec3(-1, 0, 1)));
  CHECK(near(a[1], Vec3(-1, 0, 0)));
  CHECK(near(a[2], Vec3(0, 0, 2)));
  CHECK(near(a[3], Vec3(0, 0, 1)));
}

TEST_CASE("query: tropism bends the heading after each drawn step") {
  // Heading +X after -(90); F(1) reaches (1, 0, 0), then H x T = (1,0,0) x (0,0,-1) = (0,1,0)
  // turns H by 0.5 rad around +Y: (cos 0.5, 0, -sin 0.5). The next F(1) steps along it.
  std::vector<Vec3> a =
      answers("tropism: 0 0 -1, 0.5\naxiom: -(90) F(1) ?P(0, 0, 0) ?H(0, 0, 0) F(1) ?P(0, 0, 0)\n");
  REQUIRE(a.size() == 3);
  CHECK(near(a[0], Vec3(1, 0, 0)));
  CHECK(near(a[1], Vec3(std::cos(0.5), 0, -std::sin(0.5))));
  CHECK(near(a[2], Vec3(1 + std::cos(0.5), 0, -std::sin(0.5))));
}

TEST_CASE("query: interpretation rules expand the modules before a query first") {
  // A reads as F(2) +(90): (0, 0, 2), heading -X; B as F(3): (-3, 0, 2).
  std::vector<Vec3> a = answers(
      "axiom: A ?P(0, 0, 0) ?H(0, 0, 0) B ?P(0, 0, 0)\n"
      "interpretation:\nA --> F(2) +(90)\nB --> F(3)\n");
  REQUIRE(a.size() == 3);
  CHECK(near(a[0], Vec3(0, 0, 2)));
  CHECK(near(a[1], Vec3(-1, 0, 0)));
  CHECK(near(a[2], Vec3(-3, 0, 2)));
  // To their maximum depth: A reads as C C, each C as F(1), so A climbs 2.
  CHECK(near(answers("axiom: A ?P(0, 0, 0)\ninterpretation:\nmaximum depth: 3\nA --> C C\n"
                     "C --> F(1)\n")
                 .at(0),
             Vec3(0, 0, 2)));
  // A context of the derived string chooses the rule: only the A before B climbs.
  CHECK(
      near(answers("axiom: A ?P(0, 0, 0) A B ?P(0, 0, 0)\ninterpretation:\nA > B --> F(5)\n").at(1),
           Vec3(0, 0, 5)));
}

TEST_CASE("query: the axiom's queries are answered before the first step reads them") {
  // At step 0 the query stands at (0, 0, 4), so the first step sees z = 4 and rewrites A.
  const char* src = "axiom: F(4) A ?P(0, 0, 0)\nA > ?P(x, y, z) : z > 3 --> B\n";
  CHECK(answered(src, 1) == "F(4) B ?P(0, 0, 4)");
  CHECK(answered(src, 0) == "F(4) A ?P(0, 0, 4)");
}

TEST_CASE("query: a production that reads the position prunes (synthetic topiary)") {
  // Step k (k <= 3) reads the query the step before left at z = k - 1 < 3 and adds one F(1);
  // step 4 reads z = 3 and stops. So min(n, 3) segments; each step before the stop adds one
  // ?P, the old ones staying: F^k A ?P^(k+1).
  const char* src = "axiom: A ?P(0, 0, 0)\nA > ?P(x, y, z) : z < 3 --> F(1) A ?P(0, 0, 0)\n";
  const std::size_t expected[] = {0, 1, 2, 3, 3, 3, 3, 3};
  for (int n = 0; n < 8; ++n) {
    INFO("n = " << n);
    std::string s = answered(src, n);
    CHECK(count(s, 'F') == expected[n]);
    CHECK(count(s, '?') == expected[n] + 1);
  }
  CHECK(answered(src, 6) == "F(1) F(1) F(1) A ?P(0, 0, 3) ?P(0, 0, 3) ?P(0, 0, 3) ?P(0, 0, 3)");
  // grow() draws what the answered derivation left: three unit segments up to z = 3.
  lsys::ir::Program p = lsys::test::compile_ok(src);
  lsys::geom::Geometry g = lsys::grow::grow(p, options_for(p, 10)).geometry;
  REQUIRE(g.segments.size() == 3);
  CHECK(near(g.segments.back().end, Vec3(0, 0, 3)));
  // Steps of 0.75 reach z = 3 after four: 0, 0.75, 1.5, 2.25 are below 3.
  CHECK(count(answered("axiom: A ?P(0, 0, 0)\nA > ?P(x, y, z) : z < 3 --> F(0.75) A\n", 9), 'F') ==
        4);
}

TEST_CASE("query: the topiary example stays inside its sphere and stops growing") {
  lsys::Compilation c = lsys::compile_file(std::string(LSYS_SOURCE_DIR) + "/examples/topiary.lsys");
  REQUIRE(c.program);
  const lsys::ir::Program& p = *c.program;
  // A shoot grows while its tip is inside the sphere (radius 3 around (0, 0, 4)), so no point
  // lies further out than one step of 0.3; once every tip is out, nothing changes.
  lsys::geom::Geometry g = lsys::grow::grow(p, options_for(p, 30)).geometry;
  REQUIRE(g.segments.size() > 1000);
  for (const lsys::geom::Segment& s : g.segments) CHECK((s.end - Vec3(0, 0, 4)).norm() < 3.3);
  CHECK(lsys::grow::derive(p, options_for(p, 40)).stats.modules ==
        lsys::grow::derive(p, options_for(p, 60)).stats.modules);
}

TEST_CASE("query: decomposition runs before the answers of each step") {
  // B decomposes into F(2) in the same step, so the query after it already stands at z = 2.
  const char* src = "axiom: B ?P(0, 0, 0)\nB --> B\ndecomposition:\nB --> F(2)\n";
  CHECK(answered(src, 1) == "F(2) ?P(0, 0, 2)");
}

TEST_CASE("query: stochastic growth with queries is identical for 1 and 2 threads") {
  // Branching at random lengths and angles while inside a sphere of radius 2: a topiary, large
  // enough (over twice the chunk of 4 * 4096 modules that two threads cut) for the steps to
  // run in several chunks.
  const char* src =
      "seed: 5\naxiom: A ?P(0, 0, 0)\n"
      "A > ?P(x, y, z) : x*x + y*y + z*z < 4 --> F(rand(0.1, 0.3)) [ +(rand(10, 40)) A "
      "?P(0, 0, 0) ] /(137.5) A ?P(0, 0, 0) : 0.7\n"
      "A > ?P(x, y, z) : x*x + y*y + z*z < 4 --> F(0.2) A ?P(0, 0, 0) : 0.3\n"
      "?P(x, y, z) -->\n";
  lsys::ir::Program p = lsys::test::compile_ok(src);
  CHECK(lsys::grow::derive(p, options_for(p, 24)).stats.modules > 2 * 4 * 4096);
  std::string one = answered(src, 24, 1);
  CHECK(answered(src, 24, 2) == one);
  CHECK(answered(src, 24, 1) == one);
  // The sphere prunes: unanswered, every query reads the origin and every A grows.
  CHECK(lsys::test::derive_text(src, 24).size() > one.size());
}

TEST_CASE("query: has_queries sees a query anywhere in the program") {
  CHECK_FALSE(lsys::turtle::has_queries(lsys::test::compile_ok("axiom: F\nF --> FF\n")));
  CHECK(lsys::turtle::has_queries(lsys::test::compile_ok("axiom: F\nF --> F ?U(0, 0, 0)\n")));
  CHECK(lsys::turtle::has_queries(
      lsys::test::compile_ok("axiom: A\nA > ?H(x, y, z) : x > 0 --> B\n")));
}
