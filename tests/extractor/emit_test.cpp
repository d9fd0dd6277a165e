// The grammars the extractor writes: exact mode regrows the measured skeleton (derived,
// drawn by the turtle and compared with the input), compact mode grows a tree of the same
// architecture; both compile without a diagnostic and are fixed points of the printer.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <Eigen/Geometry>

#include "lsys/compiler/printer.hpp"
#include "lsys/extractor/emit.hpp"
#include "lsys/extractor/tree.hpp"
#include "lsys/grow/grow.hpp"
#include "lsys/scan/scan.hpp"
#include "lsys/skeleton/compare.hpp"
#include "lsys/turtle/skeleton.hpp"
#include "lsys/turtle/turtle.hpp"
#include "support.hpp"

using namespace lsys;
using namespace lsys::extract;
using Eigen::Vector3d;
using lsys::core::SkeletonNode;

namespace {

std::size_t add(Tree& t, std::size_t parent, const Vector3d& p, double r) {
  SkeletonNode n;
  n.id = static_cast<std::int64_t>(t.skeleton.size());
  n.position = p;
  n.radius = r;
  n.parent = static_cast<std::int64_t>(parent);
  t.skeleton.push_back(n);
  return t.skeleton.size() - 1;
}

// A curved path from node `from`: `pieces` edges of `step`, starting along `dir` and turning
// by `bend` degrees per edge around `axis`, the radius going from r0 to r1. Returns its end.
std::size_t arm(Tree& t, std::size_t from, Vector3d dir, const Vector3d& axis, double bend,
                int pieces, double step, double r0, double r1) {
  const Eigen::AngleAxisd turn(bend * M_PI / 180, axis.normalized());
  dir.normalize();
  std::size_t k = from;
  for (int i = 1; i <= pieces; ++i) {
    const double r = r0 + (r1 - r0) * i / pieces;
    k = add(t, k, t.skeleton[k].position + step * dir, r);
    dir = turn * dir;
  }
  return k;
}

// Five layers from a root away from the origin: a curved trunk, a Y fork with a horizontal
// arm and a leader, which ends in a K fork: a drooping arm, and two arms ending in Y forks.
Tree curved_tree() {
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {1.5, -2, 0.3}, 0.1});
  const std::size_t a = arm(t, 0, {0, 0, 1}, {1, 0, 0}, 1, 10, 0.1, 0.1, 0.08);
  arm(t, a, {1, 0, 0}, {0, 0, 1}, 2, 8, 0.1, 0.03, 0.02);  // horizontal, curving sideways
  const std::size_t b = arm(t, a, {0.2, 0.1, 1}, {0, 1, 0}, 1.5, 8, 0.1, 0.07, 0.06);
  arm(t, b, {-1, 0, 0.2}, {0, -1, 0}, 8, 10, 0.08, 0.03, 0.015);  // drooping
  const std::size_t c = arm(t, b, {0, 0, 1}, {1, 0, 0}, 1, 6, 0.1, 0.05, 0.04);
  arm(t, c, {0.5, 0.5, 1}, {1, -1, 0}, 3, 5, 0.06, 0.03, 0.02);
  arm(t, c, {-0.5, -0.3, 1}, {0, 1, 0}, 4, 5, 0.06, 0.03, 0.02);
  const std::size_t d = arm(t, b, {0.3, -1, 0.5}, {1, 0, 0}, 3, 6, 0.07, 0.04, 0.03);
  arm(t, d, {0.5, -1, 0.2}, {0, 0, 1}, 2, 4, 0.05, 0.02, 0.015);
  arm(t, d, {0, -1, 1}, {1, 0, 0}, -2, 4, 0.05, 0.02, 0.015);
  build_topology(t);
  return t;
}

// A unit vector at `angle` degrees from d, at azimuth `azimuth` degrees around it.
Vector3d around(const Vector3d& d, double angle, double azimuth) {
  Vector3d p = d.cross(Vector3d::UnitZ());
  if (p.norm() < 1e-6) p = d.cross(Vector3d::UnitX());
  p = Eigen::AngleAxisd(azimuth * M_PI / 180, d) * p.normalized();
  const double a = angle * M_PI / 180;
  return (std::cos(a) * d + std::sin(a) * p).normalized();
}

// A regular tree of 7 layers: the leader forks at every layer, as a K on layers 3 and 6 and
// as a Y elsewhere; every other side branch forks in turn, the others end.
struct Generator {
  Tree tree;
  int count = 0;

  void grow(std::size_t from, const Vector3d& dir, double length, double radius, int layer,
            bool fork) {
    const std::size_t end =
        arm(tree, from, dir, {dir.y(), -dir.x(), 0}, 2, 4, length / 4, radius, radius * 0.9);
    if (layer == 7 || !fork) return;
    const int k = layer % 3 == 0 ? 3 : 2;
    for (int j = 1; j < k; ++j) {
      const double azimuth = 137.5 * count + 360.0 * j / k;
      grow(end, around(dir, 40, azimuth), length * 0.7, radius * 0.6, layer + 1, ++count % 2);
    }
    grow(end, around(dir, 10, 137.5 * count), length * 0.85, radius * 0.8, layer + 1, true);
  }
};

Tree generated_tree() {
  Generator g;
  g.tree.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.2});
  g.grow(0, {0, 0, 1}, 2, 0.2, 2, true);
  build_topology(g.tree);
  return g.tree;
}

const Provenance kFrom{"tree-01.xyz", 1234, {"slicing geodesic", "interval 0.03"}};

// Compiles with no diagnostic at all, and is a fixed point of the printer.
ir::Program clean(const std::string& text) {
  Compilation c = compile_source("grammar.lsys", text);
  INFO(test::diagnostics_text(c));
  CHECK(c.diagnostics.all().empty());
  REQUIRE(c.program.has_value());
  ParsedSource again = parse_source("grammar.lsys", text);
  CHECK(again.diagnostics.all().empty());
  CHECK(print(again.file, again.names) == text);
  return std::move(*c.program);
}

geom::Geometry regrow(const ir::Program& p, std::uint32_t steps) {
  grow::Options o;
  o.derive.steps = steps;
  o.derive.seed = p.seed;
  o.derive.threads = 1;
  return grow::grow(p, o).geometry;
}

// The measured skeleton, moved so that its root is at the origin.
lsys::core::Skeleton as_skeleton(const Tree& t) {
  lsys::core::Skeleton s{t.skeleton};
  for (SkeletonNode& n : s.nodes) n.position -= t.skeleton[0].position;
  return s;
}

// The topology of what the turtle drew.
Tree topology_of(const geom::Geometry& g) {
  Tree t;
  t.skeleton = turtle::skeleton_of(g).nodes;
  build_topology(t);
  return t;
}

std::size_t forks_of_class(const Tree& t, std::size_t children) {
  return static_cast<std::size_t>(
      std::count_if(t.nodes.begin(), t.nodes.end(),
                    [&](const TopoNode& n) { return n.children.size() == children; }));
}

double height(const Tree& t) {
  double top = 0;
  for (const SkeletonNode& n : t.skeleton)
    top = std::max(top, n.position.z() - t.skeleton[0].position.z());
  return top;
}

bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace

TEST_CASE("emit: exact grammar of a chain, literally") {
  // lsys::core::Up 1, then 1 along +Y. The first piece needs no rotation; the second, seen from the
  // frame H = Z, L = -X, U = -Y, lies along -U: a pitch down of 90 degrees.
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.1});
  add(t, add(t, 0, {0, 0, 1}, 0.1), {0, 1, 1}, 0.05);
  build_topology(t);
  const std::string text = lsys::extract::text(exact_grammar(t, kFrom));
  clean(text);
  CHECK(has(text, "\ndefine Kids = [1, 2, 2]\n"));
  CHECK(has(text, "\ndefine Pieces = [0, 0, 2]\n"));
  CHECK(has(text, "\ndefine Pitch = [0, 90]\n"));
  CHECK(has(text, "\ndefine Width = [0.2, 0.1]\n"));
  CHECK(has(text, "\ndefine Length = [1, 1]\n"));
  CHECK(test::derive_text(text) == "[+(0)&(0)!(0.2)F(1)+(0)&(90)!(0.1)F(1)]");

  // Compact mode: the trunk alone, one step as long as its path, drawn by the root.
  const std::string compact = lsys::extract::text(compact_grammar(t, Provenance{}));
  CHECK(has(compact, "\nlsystem: tree\n"));
  CHECK(has(compact, "\nR --> &(Lean) !(Width0) F(Length0) A(2, Width0)\n"));
  const ir::Program p = clean(compact);
  const geom::Geometry g = regrow(p, p.derivation_length);
  REQUIRE(g.segments.size() == 1);
  CHECK((g.segments[0].end - g.segments[0].start).norm() == doctest::Approx(2));

  // A lone root has no branch to write.
  Tree lone;
  lone.skeleton.push_back(SkeletonNode{});
  build_topology(lone);
  CHECK_THROWS_AS(exact_grammar(lone, kFrom), lsys::core::InputError);
  CHECK_THROWS_AS(compact_grammar(lone, kFrom), lsys::core::InputError);
}

TEST_CASE("emit: exact grammar regrows a curved, branching skeleton") {
  const Tree t = curved_tree();
  REQUIRE(t.nodes.size() == 11);
  CHECK(forks_of_class(t, 2) == 3);
  CHECK(forks_of_class(t, 3) == 1);
  CHECK(t.skeleton[t.segments[3].path.back()].position.z() <  // the drooping arm ends low
        t.skeleton[t.segments[3].path.front()].position.z() - 0.2);
  const Grammar g = exact_grammar(t, kFrom);
  const std::string text = lsys::extract::text(g);
  const ir::Program p = clean(text);
  CHECK(g.layers == 5);
  CHECK(p.derivation_length == 5);
  CHECK(g.productions == 5);
  CHECK(has(text,
            "# lsys extract, exact mode: tree-01.xyz (1234 points)\n"
            "# options: slicing geodesic, interval 0.03\n"));
  CHECK(has(text, "# root at (1.5, -2, 0.3) in the working frame"));
  CHECK(has(text, "# Table 4: branches 10, layers 5, nodes 11, growth units 66, productions 5\n"));

  const geom::Geometry drawn = regrow(p, p.derivation_length);
  CHECK(drawn.segments.size() == t.skeleton.size() - 1);  // one F per skeleton edge
  const skeleton::Comparison c =
      skeleton::compare(as_skeleton(t), turtle::skeleton_of(drawn), 0.005);
  CHECK(c.recall >= 0.99);
  CHECK(c.precision >= 0.99);
  CHECK(c.fork_recall == 1);
  CHECK(c.truth_forks == 4);
  CHECK(c.hausdorff < 1e-5);
  REQUIRE(c.radius_median.has_value());
  CHECK(*c.radius_median < 1e-6);

  // Step i draws the segments of layer i.
  for (std::uint32_t steps = 1; steps <= 4; ++steps) {
    std::size_t pieces = 0;
    for (const Segment& s : t.segments)
      if (s.layer <= static_cast<int>(steps)) pieces += s.path.size() - 1;
    CHECK(regrow(p, steps).segments.size() == pieces);
  }
}

TEST_CASE("emit: exact grammar of a tree that forks at its root") {
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.1});
  arm(t, 0, {1, 0, 1}, {0, 1, 0}, 5, 6, 0.1, 0.05, 0.04);
  arm(t, 0, {-1, 0.5, 1}, {0, 1, 0}, -5, 6, 0.1, 0.05, 0.04);
  build_topology(t);
  const std::string text = lsys::extract::text(exact_grammar(t, kFrom));
  CHECK(has(text, "axiom: !(0.2) F(0) N(0)"));
  const ir::Program p = clean(text);
  const skeleton::Comparison c =
      skeleton::compare(as_skeleton(t), turtle::skeleton_of(regrow(p, p.derivation_length)), 0.005);
  CHECK(c.recall >= 0.99);
  CHECK(c.precision >= 0.99);
  CHECK(c.truth_forks == 1);
  CHECK(c.fork_recall == 1);
  clean(lsys::extract::text(compact_grammar(t, kFrom)));
}

TEST_CASE("emit: compact grammar grows a tree of the same architecture") {
  const Tree t = generated_tree();
  REQUIRE(t.nodes.size() > 40);
  REQUIRE(forks_of_class(t, 3) > 0);
  const Grammar g = compact_grammar(t, kFrom);
  const std::string text = lsys::extract::text(g);
  const ir::Program p = clean(text);
  CHECK(g.layers == 7);
  CHECK(p.derivation_length == 7);
  // R, A as Y or K, B as tip, Y or K.
  CHECK(g.productions == 6);
  CHECK(g.symbols < t.skeleton.size() / 2);
  CHECK(has(text, "# lsys extract, compact mode: tree-01.xyz (1234 points)\n"));
  CHECK(has(text, "\ntropism: 0 0 -1, Bend\n"));

  // The side nodes' class frequencies are tables by layer (the compiler cannot check their
  // sums); each layer's sum to 1.
  std::vector<double> sums;
  for (std::size_t k = 0; k < p.tables.size(); ++k) {
    if (p.table_names[k].rfind("PSide", 0) != 0) continue;
    sums.resize(p.tables[k].size(), 0);
    for (std::size_t i = 0; i < sums.size(); ++i) sums[i] += p.tables[k][i];
  }
  CHECK(sums.size() == 6);
  for (double sum : sums) CHECK(sum == doctest::Approx(1).epsilon(1e-12));

  const Tree grown = topology_of(regrow(p, p.derivation_length));
  int layers = 0;
  for (const TopoNode& n : grown.nodes) layers = std::max(layers, n.layer);
  CHECK(layers == 7);
  INFO("height " << height(grown) << " measured " << height(t));
  CHECK(std::abs(height(grown) / height(t) - 1) < 0.3);
  const double forks = static_cast<double>(forks_of_class(t, 2) + forks_of_class(t, 3));
  const double grown_forks =
      static_cast<double>(forks_of_class(grown, 2) + forks_of_class(grown, 3));
  INFO("forks " << grown_forks << " measured " << forks);
  CHECK(grown_forks / forks > 1.0 / 3);
  CHECK(grown_forks / forks < 3);
  CHECK(forks_of_class(grown, 2) > 0);
  CHECK(forks_of_class(grown, 3) > 0);
}

TEST_CASE("emit: compact statistics fitted apart write the same grammar") {
  const Tree t = generated_tree();
  const CompactStatistics s = fit_compact(t);
  // The header's figures are the measured tree's; 7 layers as the grammar above derives.
  CHECK(s.branches == t.segments.size());
  CHECK(s.nodes == t.nodes.size());
  CHECK(s.skeleton_nodes == t.skeleton.size());
  CHECK(s.layers == 7);
  // The side nodes counted by layer are the side nodes counted; the tables by layer have an
  // entry for every layer before the last.
  std::size_t by_layer = 0, side = 0;
  for (const CompactStatistics::Frequencies& layer : s.side_by_layer)
    for (const auto& [k, n] : layer) by_layer += n;
  for (const auto& [k, n] : s.side) side += n;
  CHECK(by_layer == side);
  CHECK(s.side_by_layer.size() == 6);
  CHECK(s.length_side.size() == 6);
  CHECK(s.att_main.size() == 6);
  CHECK(lsys::extract::text(compact_grammar(s, kFrom)) ==
        lsys::extract::text(compact_grammar(t, kFrom)));

  Tree lone;
  lone.skeleton.push_back(SkeletonNode{});
  build_topology(lone);
  CHECK_THROWS_AS(fit_compact(lone), lsys::core::InputError);
}

// A leader that zigzags, as on a real scan's crown: ten segments of 1 turning 40 degrees from
// the vertical to alternate sides, each fork with a short side branch rolled 90 degrees on.
Tree zigzag_tree() {
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.2});
  std::size_t k = add(t, 0, {0, 0, 1}, 0.2);
  const double s = std::sin(40 * M_PI / 180), c = std::cos(40 * M_PI / 180);
  for (int i = 0; i < 10; ++i) {
    const double side = i % 2 ? -1 : 1;
    const Vector3d at = t.skeleton[k].position;
    const double azimuth = i * M_PI / 2;
    add(t, k, at + 0.4 * Vector3d(std::cos(azimuth), std::sin(azimuth), 0.5), 0.05);
    k = add(t, k, at + Vector3d(side * s, 0, c), 0.2 - 0.01 * i);
  }
  build_topology(t);
  return t;
}

TEST_CASE("emit: compact grammar grows a wandering leader straight, to its measured height") {
  const Tree t = zigzag_tree();
  const std::string text = lsys::extract::text(compact_grammar(t, kFrom));
  const ir::Program p = clean(text);
  const Tree grown = topology_of(regrow(p, p.derivation_length));
  // The measured leader reaches 1 + 10 cos 40 = 8.66 and ends above its root: grown straight
  // up, it rises as high. Bent 80 degrees at each node (its measured bend) in directions that
  // roll on, it would lean and rise far less.
  INFO(text);
  CHECK(height(t) == doctest::Approx(8.66).epsilon(0.01));
  CHECK(height(grown) == doctest::Approx(height(t)).epsilon(0.02));
  double lean = 0;
  for (const SkeletonNode& n : grown.skeleton)
    lean = std::max(lean, std::hypot(n.position.x(), n.position.y()));
  CHECK(lean < 1.5);
}

TEST_CASE("emit: both grammars of the paper's tree") {
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.5});
  const std::size_t n21 = add(t, add(t, 0, {0, 0, 2}, 0.45), {0, 0, 4}, 0.4);
  const std::size_t n31 = add(t, n21, {-3, 0, 8}, 0.3);
  t.joints.push_back(n31);
  add(t, n21, {0, 0, 6}, 0.2);
  const std::size_t n33 = add(t, n21, {3, 0, 8}, 0.25);
  const std::size_t n41 = add(t, n31, {-3, 0, 10}, 0.2);
  add(t, n33, {7, 0, 8}, 0.1);
  const std::size_t n43 = add(t, n33, {3, 0, 11}, 0.2);
  t.joints.push_back(n43);
  for (const Vector3d& p : {Vector3d(-6, 0, 14), Vector3d(-3, 0, 12), Vector3d(0, 0, 14)})
    add(t, n41, p, 0.1);
  add(t, n43, {3, 0, 12}, 0.1);
  build_topology(t);

  const std::string exact = lsys::extract::text(exact_grammar(t, kFrom));
  clean(exact);
  CHECK(has(exact, "# Table 4: branches 11, layers 5, nodes 12, growth units 12, productions 5"));
  CHECK(has(exact, "\nderivation length: Layers\n"));

  const Grammar compact = compact_grammar(t, kFrom);
  const std::string text = lsys::extract::text(compact);
  clean(text);
  CHECK(compact.layers == 5);
  CHECK(has(text, "\ndefine Layers = 5"));
  // Worked out by hand. Main children carry the most length: N2.1's is N3.1 (19 against
  // 13), N3.3's N4.3 (4 against 4, the straighter), N4.1's (-6, 0, 14) (5 against 5 and 2,
  // leaning like (0, 0, 14), the first wins). The leader, root to (-6, 0, 14) at layer 5,
  // grows straight along (-6, 0, 14): Lean atan(6 / 14); its segments of layers 1 to 4,
  // (0, 0, 4), (-3, 0, 4), (0, 0, 2) and (-3, 0, 4), reach 56, 74, 28 and 74 over
  // sqrt(232) along it. The other main children: N4.3 (3, layer 3) and (3, 0, 12) (1, layer
  // 4); layers 1 and 2 take their median, 2. Side children: 2 and 5 in layer 2, 4 in layer
  // 3, 2 and 5 in layer 4; layer 1 takes the median of all, 4.
  CHECK(has(text, "\ndefine LeaderLayers = 5"));
  CHECK(has(text, "\ndefine Lean = 23.1986"));
  CHECK(has(text, "\ndefine Length0 = 3.67658"));
  CHECK(has(text, "\ndefine LengthLeader = [3.67658, 4.85834, 1.83829, 4.85834]\n"));
  CHECK(has(text, "\ndefine LengthMain = [2, 2, 3, 1]\n"));
  CHECK(has(text, "\ndefine LengthSide = [4, 3.5, 4, 3.5]\n"));
}
