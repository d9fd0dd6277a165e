// Compact mode's grammar: the limbs in tables, placed and aimed as measured (worked out by
// hand below), the other branches generated from statistics by order; it compiles without a
// diagnostic, is a fixed point of the printer, and a person's edits to it change the tree as
// the edit says.
#include <cmath>
#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <fmt/format.h>

#include "lsys/skeleton/compare.hpp"
#include "trees.hpp"

using namespace lsys;
using namespace lsys::extract;
using namespace lsys::test;

namespace {

// A stem of 120 edges of 0.1 with a horizontal lateral at each of its first 100 nodes,
// lateral i (from the bottom, 1 to 100) 0.2 + 0.01 i long, alternately toward +X and -X, in
// edges of 0.1 and a shorter last one: the unit, the median edge, is 0.1.
Tree comb() {
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.2});
  std::size_t k = 0;
  for (int i = 1; i <= 100; ++i) {
    k = add(t, k, {0, 0, 0.1 * i}, 0.2);
    const double l = 0.2 + 0.01 * i, side = i % 2 ? 1 : -1;
    std::size_t c = k;
    for (double x = 0.1; x < l + 0.1; x += 0.1)
      c = add(t, c, {side * std::min(x, l), 0, 0.1 * i}, 0.02);
  }
  for (int i = 101; i <= 120; ++i) k = add(t, k, {0, 0, 0.1 * i}, 0.2);
  build_topology(t);
  return t;
}

// A vertical stem of 4 unit edges with one limb from its node at z = 2 to (1, 0, 3) in two
// edges: 45 degrees from the stem, toward +X.
Tree stem_and_limb() {
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.1});
  std::size_t k = 0;
  for (int z = 1; z <= 4; ++z) k = add(t, k, {0, 0, double(z)}, 0.1);
  add(t, add(t, 2, {0.5, 0, 2.5}, 0.05), {1, 0, 3}, 0.05);
  build_topology(t);
  return t;
}

// The highest point drawn, the farthest from the vertical through the root and from the
// planes x = 0 and y = 0, and the segments.
struct Extent {
  double height = 0, reach = 0, x = 0, y = 0;
  std::size_t segments = 0;
};
Extent extent(const geom::Geometry& g) {
  Extent e;
  e.segments = g.segments.size();
  for (const geom::Segment& s : g.segments)
    for (const Eigen::Vector3d& p : {s.start, s.end}) {
      e.height = std::max(e.height, p.z());
      e.reach = std::max(e.reach, std::hypot(p.x(), p.y()));
      e.x = std::max(e.x, std::abs(p.x()));
      e.y = std::max(e.y, std::abs(p.y()));
    }
  return e;
}

// The end of a segment drawn farthest along coordinate `axis` (0: x, 2: z), the origin if
// none is beyond it.
Eigen::Vector3d farthest(const geom::Geometry& g, int axis) {
  Eigen::Vector3d best = Eigen::Vector3d::Zero();
  for (const geom::Segment& s : g.segments)
    if (s.end[axis] > best[axis]) best = s.end;
  return best;
}

Extent grown(const std::string& text, CompileOptions o = {}) {
  Compilation c = compile_source("edited.lsys", text, o);
  INFO(diagnostics_text(c));
  REQUIRE(c.program.has_value());
  return extent(regrow(*c.program, c.program->derivation_length));
}

// The grammar's table `name` with every entry passed through `f`.
template <class F>
std::string edit_table(const std::string& text, const std::string& name, F f) {
  const std::string head = "\ndefine " + name + " = [";
  const std::size_t start = text.find(head);
  REQUIRE(start != std::string::npos);
  const std::size_t from = start + head.size(), to = text.find(']', from);
  std::string values, entry;
  std::stringstream in(text.substr(from, to - from));
  for (int i = 0; std::getline(in, entry, ','); ++i)
    values += (i ? ", " : "") + fmt::format("{}", f(i, std::stod(entry)));
  return text.substr(0, from) + values + text.substr(to);
}

}  // namespace

TEST_CASE("compact: a stem and a limb, worked out by hand") {
  const Tree t = stem_and_limb();
  const Grammar g = compact_grammar(t, kFrom);
  const std::string text = lsys::extract::text(g);
  const ir::Program p = clean(text);
  INFO(text);
  CHECK(has(text, "# lsys extract, compact mode: tree-01.xyz (1234 points)\n"));
  // The stem, chord (0, 0, 4), lies along the turtle's first heading: no roll, no angle. At
  // z = 2 the turtle's frame is still H = +Z, L = -X, U = -Y; the limb's chord (1, 0, 1) is
  // under H after rolling 90 degrees (-U becomes +X), then 45 degrees down from H. Both are
  // straight; the unit is the median edge, 1.
  CHECK(has(text, "\ndefine Limbs = 2 "));
  CHECK(has(text, "\ndefine Unit = 1 "));
  CHECK(has(text, "\ndefine Parent = [-1, 0]\n"));
  CHECK(has(text, "\ndefine Position = [0, 2]\n"));
  CHECK(has(text, "\ndefine Roll = [0, 90]\n"));
  CHECK(has(text, "\ndefine Angle = [0, 45]\n"));
  CHECK(has(text, "\ndefine Length = [4, 1.41421]\n"));
  CHECK(has(text, "\ndefine Bend = [0, 0]\n"));
  CHECK(has(text, "\ndefine Order = [0, 1]\n"));
  CHECK(has(text, "\ndefine First = [1, 2]\n"));
  // No other axis: nothing is generated.
  CHECK(has(text, "\ndefine Lateral = [0, 0, 0]\n"));
  // The stem grows a unit a step, 4 steps; the limb starts in the stem's second unit, so
  // after step 2, and grows its 2 units in steps 3 and 4.
  CHECK(has(text, "\ndefine Age = 4 "));
  CHECK(p.derivation_length == 4);

  const geom::Geometry grown = regrow(p, p.derivation_length);
  CHECK((farthest(grown, 2) - Eigen::Vector3d(0, 0, 4)).norm() < 1e-5);
  CHECK((farthest(grown, 0) - Eigen::Vector3d(1, 0, 3)).norm() < 1e-5);
  // Two steps: half the stem, and the limb not yet started.
  const Extent young = extent(regrow(p, 2));
  CHECK(young.height == doctest::Approx(2));
  CHECK(young.reach < 1e-9);

  Tree lone;
  lone.skeleton.push_back(SkeletonNode{});
  build_topology(lone);
  CHECK_THROWS_AS(compact_grammar(lone, kFrom), lsys::core::InputError);
}

TEST_CASE("compact: a limb that curves regrows as the arc it was measured on") {
  // From the stem at z = 1, a limb leaves horizontally toward +X and curves up by 60
  // degrees on a circle of radius 2: its end is at (2 sin 60, 0, 1 + 2 (1 - cos 60)).
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.1});
  std::size_t k = 0, base = 0;
  for (int i = 1; i <= 18; ++i) {
    k = add(t, k, {0, 0, i * M_PI / 18}, 0.1);
    if (i == 6) base = k;
  }
  std::size_t c = base;
  for (int i = 1; i <= 12; ++i) {
    const double a = i * 5 * M_PI / 180;
    c = add(t, c, {2 * std::sin(a), 0, t.skeleton[base].position.z() + 2 * (1 - std::cos(a))},
            0.03);
  }
  build_topology(t);
  const CompactStatistics s = fit_compact(t);
  REQUIRE(s.limbs.size() == 2);
  // It leaves at 90 degrees from the stem (its chord at 60, half its turn away) and turns 60
  // degrees back toward the stem's heading over its arc of 2 pi / 3, a bend of
  // 60 / (2 pi / 3) degrees per unit of length: rolled 180 degrees to bend toward +Z.
  CHECK(s.limbs[1].angle == doctest::Approx(90).epsilon(0.01));
  CHECK(s.limbs[1].length == doctest::Approx(2 * M_PI / 3).epsilon(0.01));
  CHECK(s.limbs[1].bend == doctest::Approx(60 / (2 * M_PI / 3)).epsilon(0.02));
  CHECK(std::abs(s.limbs[1].twist) == doctest::Approx(180).epsilon(0.01));
  const ir::Program p = clean(lsys::extract::text(compact_grammar(s, kFrom)));
  const Eigen::Vector3d tip = farthest(regrow(p, p.derivation_length), 0);
  CHECK((tip - t.skeleton[c].position).norm() < 0.02);
}

TEST_CASE("compact: the axes that carry the most are the limbs, a table's worth") {
  const CompactStatistics s = fit_compact(comb());
  // The stem and the 63 longest laterals, 38 to 100; the 37 others are generated.
  REQUIRE(s.limbs.size() == 64);
  double shortest = 1e9;
  for (std::size_t j = 1; j < s.limbs.size(); ++j) {
    CHECK(s.limbs[j].parent == 0);
    shortest = std::min(shortest, s.limbs[j].length);
  }
  CHECK(shortest == doctest::Approx(0.2 + 0.01 * 38));
  // The generated laterals: the median of 0.21 ... 0.57, horizontal (90 degrees from the
  // stem) and straight, alternating sides (a divergence of 180 degrees), 37 of them over
  // the stem's 12 / 0.1 units.
  CHECK(s.unit == doctest::Approx(0.1));
  CHECK(s.orders.length[1] == doctest::Approx(0.39));
  CHECK(s.orders.angle[1] == doctest::Approx(90));
  CHECK(s.orders.bend[1] == doctest::Approx(0).epsilon(1e-9));
  CHECK(s.orders.divergence[0] == doctest::Approx(180));
  CHECK(s.orders.phase[1] == doctest::Approx(90));  // toward +-X from the stem's -U, +Y
  CHECK(s.orders.lateral[0] == doctest::Approx(37.0 / 120));
  clean(lsys::extract::text(compact_grammar(s, kFrom)));
}

TEST_CASE("compact: a kinked stem becomes limbs that continue one another") {
  // Up 3 along Z, then 3 at 60 degrees from the vertical: one chord strays far from it.
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.1});
  std::size_t k = 0;
  for (int i = 1; i <= 6; ++i) k = add(t, k, {0, 0, 0.5 * i}, 0.1);
  for (int i = 1; i <= 6; ++i)
    k = add(t, k, {0.5 * i * std::sin(M_PI / 3), 0, 3 + 0.5 * i * std::cos(M_PI / 3)}, 0.1);
  build_topology(t);
  const CompactStatistics s = fit_compact(t);
  REQUIRE(s.limbs.size() == 2);
  CHECK(s.limbs[1].parent == 0);
  CHECK(s.limbs[1].order == 0);  // a continuation keeps its order
  CHECK(s.limbs[1].position == doctest::Approx(s.limbs[0].length));
  CHECK(s.limbs[0].length == doctest::Approx(3));
  CHECK(s.limbs[1].angle == doctest::Approx(60));
  const ir::Program p = clean(lsys::extract::text(compact_grammar(s, kFrom)));
  CHECK((farthest(regrow(p, p.derivation_length), 0) - t.skeleton[k].position).norm() < 1e-4);
}

TEST_CASE("compact: editing a table or a define changes the tree as it says") {
  const std::string text = lsys::extract::text(compact_grammar(comb(), kFrom));
  const Extent before = grown(text);
  CHECK(before.height == doctest::Approx(12).epsilon(0.01));
  CHECK(before.reach == doctest::Approx(1.2).epsilon(0.01));

  SUBCASE("longer limbs grow a wider crown") {
    const Extent after =
        grown(edit_table(text, "Length", [](int j, double v) { return j ? 1.5 * v : v; }));
    CHECK(after.reach == doctest::Approx(1.5 * before.reach).epsilon(0.01));
    CHECK(after.height == doctest::Approx(before.height));
  }
  SUBCASE("another roll turns the limbs about the stem") {
    // Without the generated laterals, the limbs alone: in the plane y = 0, then in x = 0.
    const std::string limbs = edit_table(text, "Lateral", [](int, double) { return 0; });
    const Extent straight = grown(limbs);
    const Extent turned =
        grown(edit_table(limbs, "Roll", [](int j, double v) { return j ? v + 90 : v; }));
    CHECK(straight.x == doctest::Approx(1.2).epsilon(0.01));
    CHECK(straight.y < 1e-6);
    CHECK(turned.x < 1e-6);
    CHECK(turned.y == doctest::Approx(1.2).epsilon(0.01));
  }
  SUBCASE("a smaller envelope narrows the crown") {
    // The limbs cut to a tenth: the crown is the generated laterals', up to the envelope
    // (about 1.25 toward +-X).
    const std::string crown =
        edit_table(text, "Length", [](int j, double v) { return j ? v / 10 : v; });
    const Extent wide = grown(crown);
    const Extent narrow = grown(edit_table(crown, "Envelope", [](int, double v) { return v / 5; }));
    CHECK(wide.x > 0.35);
    CHECK(narrow.x < 1.3 / 5 + 0.1);  // a unit past the envelope at most
    CHECK(narrow.height == doctest::Approx(wide.height));
  }
  SUBCASE("fewer steps grow a younger tree") {
    CompileOptions o;
    // A step grows the stem a unit of 0.1.
    o.derivation_length = 60;
    const Extent young = grown(text, o);
    CHECK(young.height == doctest::Approx(6).epsilon(0.01));
    CHECK(young.segments < before.segments / 2);
    o.defines = {{"Age", 30}};
    o.derivation_length.reset();
    CHECK(grown(text, o).height == doctest::Approx(3).epsilon(0.01));
  }
}
