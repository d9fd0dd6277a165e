// The skeletonizer on clouds built in code (points on cylinder surfaces, with noise): a
// straight stem, Y and K forks, a horizontal branch under both slicings; and on a virtual
// scan of a small tree against its true skeleton; errors; thread-count independence.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <tuple>
#include <utility>

#include "lsys/compiler/compile.hpp"
#include "lsys/extractor/reconstruct.hpp"
#include "lsys/extractor/skeletonize.hpp"
#include "lsys/grow/grow.hpp"
#include "lsys/scan/scan.hpp"
#include "lsys/skeleton/compare.hpp"
#include "lsys/turtle/skeleton.hpp"
#include "lsys/turtle/turtle.hpp"
#include "stages.hpp"
#include "support.hpp"

namespace {

using Eigen::Vector3d;
using lsys::core::PointCloud;
using lsys::extract::Options;
using lsys::extract::Slicing;
using lsys::extract::Tree;

// Points on the surface of the cylinder from a to b (radius r) on a regular grid of
// `spacing` around and along it, as a scanner's rows and columns give, with Gaussian noise of
// `noise` along the normal.
void add_cylinder(lsys::core::PointCloud& c, const Vector3d& a, const Vector3d& b, double r,
                  double spacing, double noise, std::mt19937& rng) {
  const Vector3d axis = (b - a).normalized();
  const Vector3d helper = std::abs(axis.z()) < 0.9 ? Vector3d::UnitZ() : Vector3d::UnitX();
  const Vector3d e1 = axis.cross(helper).normalized(), e2 = axis.cross(e1);
  const double length = (b - a).norm();
  const int around = static_cast<int>(2 * std::numbers::pi * r / spacing);
  const int along = static_cast<int>(length / spacing);
  std::normal_distribution<double> g(0, noise);
  for (int i = 0; i <= along; ++i)
    for (int k = 0; k < around; ++k) {
      const double phi = 2 * std::numbers::pi * k / around;
      const double rr = r + g(rng);
      const Vector3d p = a + (i * spacing) * axis + rr * (std::cos(phi) * e1 + std::sin(phi) * e2);
      c.points.push_back(p.cast<float>());
    }
}

Tree extract_tree(const lsys::core::PointCloud& c, Options o = {}) {
  Tree t = lsys::extract::skeletonize(c, o);
  lsys::extract::build_topology(t);
  return t;
}

std::size_t forks_with(const Tree& t, std::size_t children) {
  std::size_t n = 0;
  for (const auto& node : t.nodes) n += node.children.size() == children;
  return n;
}

lsys::core::Skeleton as_skeleton(const Tree& t) {
  return {t.skeleton};
}

// A polyline skeleton from a root, for comparisons: each arm a list of points after `from`.
struct Truth {
  lsys::core::Skeleton s;
  std::int64_t add(std::int64_t parent, const Vector3d& p, double r) {
    const auto id = static_cast<std::int64_t>(s.nodes.size());
    s.nodes.push_back({id, parent, p, r});
    return id;
  }
};

// A virtual scan of the tree that `source` grows (3 stations, 2 mm noise, 0.05 degree steps,
// 24-sided tubes), and its true skeleton.
std::pair<lsys::core::PointCloud, lsys::core::Skeleton> scan_tree(const std::string& source) {
  const auto p = lsys::test::compile_ok(source);
  lsys::grow::Options d;
  d.derive.steps = p.derivation_length;
  const auto g = lsys::grow::grow(p, d).geometry;
  lsys::mesh::Options mo;
  mo.tube_sides = 24;
  lsys::scan::ScanOptions so;
  so.noise_sigma = 0.002;
  so.angular_step_deg = 0.05;
  const auto scanned = lsys::scan::scan(lsys::mesh::build(g, mo), so);
  lsys::core::PointCloud c;
  for (std::size_t i = 0; i + 2 < scanned.xyz.size(); i += 3)
    c.points.emplace_back(scanned.xyz[i], scanned.xyz[i + 1], scanned.xyz[i + 2]);
  return {std::move(c), lsys::turtle::skeleton_of(g)};
}

}  // namespace

TEST_CASE("skeletonize: a straight cylinder gives one segment of the right radius") {
  std::mt19937 rng(1);
  lsys::core::PointCloud c;
  add_cylinder(c, {0, 0, 0}, {0, 0, 2}, 0.05, 0.006, 0.001, rng);
  const Tree t = extract_tree(c);
  REQUIRE(t.segments.size() == 1);
  CHECK(t.nodes.size() == 2);
  const auto& s = t.segments.front();
  CHECK(s.length == doctest::Approx(2).epsilon(0.05));
  CHECK(s.radius == doctest::Approx(0.05).epsilon(0.05));
  CHECK(s.frame.col(0).z() > 0.999);
  for (const auto& n : t.skeleton) {
    CHECK(std::hypot(n.position.x(), n.position.y()) < 0.005);
    CHECK(n.radius == doctest::Approx(0.05).epsilon(0.08));
  }
}

TEST_CASE("skeletonize: a stem whose layers come apart into arcs stays one chain") {
  // Two opposite 40-degree strips of a 0.1 m stem are not scanned over half a metre (as a
  // sparse or shaded scan leaves them): there each layer is two arcs.
  std::mt19937 rng(7);
  lsys::core::PointCloud full, c;
  add_cylinder(full, {0, 0, 0}, {0, 0, 2}, 0.1, 0.006, 0.001, rng);
  for (const auto& p : full.points) {
    const double a = std::abs(std::atan2(p.y(), p.x()));
    const bool strip = a < 0.35 || a > std::numbers::pi - 0.35;
    if (!(strip && p.z() > 0.6 && p.z() < 1.1)) c.points.push_back(p);
  }
  const Tree t = extract_tree(c);
  CHECK(t.segments.size() == 1);
  CHECK(forks_with(t, 2) == 0);
  for (const auto& n : t.skeleton) CHECK(std::hypot(n.position.x(), n.position.y()) < 0.01);
}

TEST_CASE("skeletonize: Y and K forks built in code are classified right") {
  for (std::size_t arms : {2u, 3u}) {
    CAPTURE(arms);
    std::mt19937 rng(2);
    lsys::core::PointCloud c;
    const Vector3d fork(0, 0, 1.5);
    add_cylinder(c, {0, 0, 0}, fork, 0.06, 0.006, 0.001, rng);
    Truth truth;
    const auto root = truth.add(-1, {0, 0, 0}, 0.06);
    const auto f = truth.add(root, fork, 0.06);
    for (std::size_t k = 0; k < arms; ++k) {
      const double az = 2 * std::numbers::pi * static_cast<double>(k) / static_cast<double>(arms);
      const Vector3d tip = fork + 1.2 * Vector3d(std::sin(0.6) * std::cos(az),
                                                 std::sin(0.6) * std::sin(az), std::cos(0.6));
      add_cylinder(c, fork, tip, 0.04, 0.006, 0.001, rng);
      truth.add(f, tip, 0.04);
    }
    const Tree t = extract_tree(c);
    CHECK(forks_with(t, arms) == 1);
    CHECK(forks_with(t, arms == 2 ? 3 : 2) == 0);
    const auto k = lsys::skeleton::compare(truth.s, as_skeleton(t), 0.03);
    CHECK(k.recall > 0.93);
    CHECK(k.precision > 0.97);
    CHECK(k.fork_recall == 1);
  }
}

TEST_CASE("skeletonize: a whorl of thick arms is found where the axes part") {
  // A leader and three arms of radius 0.05, 25 degrees off it: their surfaces merge for
  // 0.15 m above the whorl, where each layer holds them all in one cluster.
  // Only the union's surface is kept, as a scanner sees it.
  std::mt19937 rng(4);
  const Vector3d fork(0, 0, 1.2);
  Truth truth;
  const auto root = truth.add(-1, {0, 0, 0}, 0.06);
  const auto f = truth.add(root, fork, 0.06);
  std::vector<std::tuple<Vector3d, Vector3d, double>> parts{{{0, 0, 0}, fork, 0.06}};
  parts.emplace_back(fork, fork + Vector3d(0, 0, 1.2), 0.05);
  truth.add(f, std::get<1>(parts.back()), 0.05);
  for (const double az : {0.0, 2.1, 4.2}) {
    const double a = 25 * std::numbers::pi / 180;
    parts.emplace_back(
        fork,
        fork + 1.2 * Vector3d(std::sin(a) * std::cos(az), std::sin(a) * std::sin(az), std::cos(a)),
        0.05);
    truth.add(f, std::get<1>(parts.back()), 0.05);
  }
  lsys::core::PointCloud c;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    lsys::core::PointCloud one;
    const auto& [a, b, r] = parts[i];
    add_cylinder(one, a, b, r, 0.006, 0.001, rng);
    for (const auto& p : one.points) {
      bool inside = false;
      for (std::size_t k = 0; k < parts.size(); ++k) {
        const auto& [ka, kb, kr] = parts[k];
        const Vector3d d = (kb - ka).normalized(), q = p.cast<double>() - ka;
        const double t = q.dot(d);
        inside |= k != i && t > 0 && t < (kb - ka).norm() && (q - t * d).norm() < kr - 0.002;
      }
      if (!inside) c.points.push_back(p);
    }
  }
  const Tree t = extract_tree(c);
  CHECK(forks_with(t, 4) == 1);
  const auto k = lsys::skeleton::compare(truth.s, as_skeleton(t), 0.02);
  CHECK(k.fork_recall == 1);
  CHECK(k.recall > 0.95);
  CHECK(k.precision > 0.95);
}

TEST_CASE("skeletonize: geodesic slicing keeps a horizontal branch whole; height slicing cuts it") {
  std::mt19937 rng(3);
  lsys::core::PointCloud c;
  add_cylinder(c, {0, 0, 0}, {0, 0, 2}, 0.06, 0.006, 0.001, rng);
  add_cylinder(c, {0, 0, 1.5}, {1.5, 0, 1.5}, 0.04, 0.006, 0.001, rng);
  Truth truth;
  const auto root = truth.add(-1, {0, 0, 0}, 0.06);
  const auto f = truth.add(root, {0, 0, 1.5}, 0.06);
  truth.add(f, {0, 0, 2}, 0.06);
  truth.add(f, {1.5, 0, 1.5}, 0.04);
  const auto geodesic = lsys::skeleton::compare(truth.s, as_skeleton(extract_tree(c)), 0.03);
  CHECK(geodesic.recall > 0.9);
  CHECK(geodesic.precision > 0.95);
  CHECK(geodesic.fork_recall == 1);
  Options o;
  o.slicing = Slicing::Height;
  const auto height = lsys::skeleton::compare(truth.s, as_skeleton(extract_tree(c, o)), 0.03);
  CHECK(height.recall < geodesic.recall - 0.2);
}

TEST_CASE("skeletonize: a virtual scan of a small tree against its true skeleton") {
  const auto [c, truth] = scan_tree(R"(
    derivation length: 3
    axiom: !(0.12) F(1.2) A(0.8, 0.08)
    A(l, w) --> !(w) F(l) [ &(40) A(l * 0.8, w * 0.7) ] /(137.5) [ &(40) A(l * 0.8, w * 0.7) ]
  )");
  Options o;
  o.threads = 1;
  const Tree one = extract_tree(c, o);
  const auto k = lsys::skeleton::compare(truth, as_skeleton(one), 0.03);
  CHECK(k.recall > 0.9);
  CHECK(k.precision > 0.9);
  CHECK(k.fork_recall > 0.8);
  REQUIRE(k.radius_median.has_value());
  CHECK(*k.radius_median < 0.2);
  // The same skeleton on any number of threads.
  o.threads = 2;
  const Tree two = extract_tree(c, o);
  REQUIRE(two.skeleton.size() == one.skeleton.size());
  for (std::size_t i = 0; i < one.skeleton.size(); ++i) {
    CHECK(two.skeleton[i].position == one.skeleton[i].position);
    CHECK(two.skeleton[i].parent == one.skeleton[i].parent);
  }
}

TEST_CASE("reconstruct: a scanned tree's exact grammar checks clean and regrows it") {
  const auto [c, truth] = scan_tree(R"(
    derivation length: 2
    axiom: !(0.12) F(1.2) A(0.8, 0.08)
    A(l, w) --> !(w) F(l) [ &(40) A(l * 0.8, w * 0.7) ] /(137.5) [ &(40) A(l * 0.8, w * 0.7) ]
  )");
  lsys::extract::ReconstructOptions o;
  o.mode = lsys::extract::Mode::Exact;
  o.source = "scan.xyz";
  std::vector<double> fractions;
  o.progress = [&](const std::string&, double f) { fractions.push_back(f); };
  const lsys::extract::Reconstruction r = lsys::extract::reconstruct(c, o);
  // The text is the grammar's canonical form and compiles without a diagnostic.
  const lsys::Compilation compiled = lsys::compile_source("tree.lsys", r.text);
  CHECK(compiled.program.has_value());
  CHECK(compiled.diagnostics.all().empty());
  // Grown again, it lies on the measured skeleton; the report says so, and what it read.
  CHECK(r.report["regrowth"]["recall"].get<double>() > 0.95);
  CHECK(r.report["source"] == "scan.xyz");
  CHECK(r.report["points"]["read"] == c.points.size());
  CHECK(r.report["topology"]["skeleton_nodes"] == r.tree.skeleton.size());
  CHECK(r.forks >= 3);  // three Y forks grown, as the scan sees them
  CHECK(r.layers == r.report["topology"]["layers"].get<int>());
  // The skeleton in the file's frame matches the truth, and progress only moves forward.
  CHECK(lsys::skeleton::compare(truth, lsys::extract::file_skeleton(r.tree, c), 0.03).recall > 0.9);
  REQUIRE(!fractions.empty());
  CHECK(std::is_sorted(fractions.begin(), fractions.end()));
  CHECK(fractions.back() <= 1);
  // A cloud with no tree in it is an input error that names the source.
  lsys::core::PointCloud few;
  few.points = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
  CHECK_THROWS_WITH_AS(lsys::extract::reconstruct(few, o), doctest::Contains("scan.xyz: "),
                       lsys::core::InputError);
}

TEST_CASE("skeletonize: the ground around the tree's foot is removed") {
  // The small tree's scan, standing on a patch of ground 1.5 m around its foot, sloping 5
  // degrees, sampled every centimetre with 5 mm of noise.
  auto [c, truth] = scan_tree(R"(
    derivation length: 3
    axiom: !(0.12) F(1.2) A(0.8, 0.08)
    A(l, w) --> !(w) F(l) [ &(40) A(l * 0.8, w * 0.7) ] /(137.5) [ &(40) A(l * 0.8, w * 0.7) ]
  )");
  lsys::extract::Stats bare;
  lsys::extract::skeletonize(c, {}, &bare);
  CHECK(bare.ground == 0);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.005);
  const double slope = std::tan(5 * std::numbers::pi / 180);
  std::size_t ground = 0;
  for (double x = -1.5; x <= 1.5; x += 0.01)
    for (double y = -1.5; y <= 1.5; y += 0.01) {
      const double r = std::hypot(x, y);
      if (r > 1.5 || r < 0.06) continue;
      c.points.emplace_back(x + noise(rng), y + noise(rng), slope * x + noise(rng));
      ++ground;
    }
  lsys::extract::Stats st;
  Tree t = lsys::extract::skeletonize(c, {}, &st);
  lsys::extract::build_topology(t);
  INFO("ground " << st.ground << " of " << ground);
  CHECK(st.ground > 0.95 * static_cast<double>(ground));
  CHECK(st.ground < 1.05 * static_cast<double>(ground));
  CHECK(std::hypot(t.skeleton[0].position.x(), t.skeleton[0].position.y()) < 0.03);
  const auto k = lsys::skeleton::compare(truth, as_skeleton(t), 0.03);
  CHECK(k.recall > 0.9);
  CHECK(k.precision > 0.9);
}

TEST_CASE("skeletonize: the stages, one by one, on a stem standing on sloping ground") {
  namespace ex = lsys::extract;
  // A stem 5 cm in radius and 1.5 m tall on a disc of ground 1 m around it, sloping 5 degrees
  // up along x, sampled every 6 mm with 1 mm of noise.
  std::mt19937 rng(5);
  lsys::core::PointCloud c;
  add_cylinder(c, {0, 0, 0}, {0, 0, 1.5}, 0.05, 0.006, 0.001, rng);
  std::normal_distribution<double> noise(0, 0.001);
  const double slope = std::tan(5 * std::numbers::pi / 180);
  for (double x = -1; x <= 1; x += 0.006)
    for (double y = -1; y <= 1; y += 0.006) {
      const double r = std::hypot(x, y);
      if (r > 1 || r < 0.05) continue;
      c.points.emplace_back(x, y, slope * x + noise(rng));
    }
  const ex::Scales scales = ex::choose_scales(c, Options{});
  CHECK(scales.spacing == doctest::Approx(0.006).epsilon(0.3));
  CHECK(scales.voxel <= scales.interval);
  const ex::Voxels vox = ex::voxelize(c, scales.voxel, 1);
  const ex::Graph graph = ex::neighbourhood(vox, scales.radius, scales.interval * 1.5, 1);
  std::vector<char> removed = ex::isolated(graph);
  // The ground plane z = a x + b y + c: the slope along x, level along y, through the foot.
  const ex::Plane ground = ex::remove_ground(vox, scales.interval, scales.voxel, removed);
  CHECK(ground.x() == doctest::Approx(slope).epsilon(0.05));
  CHECK(std::abs(ground.y()) < 0.005);
  CHECK(std::abs(ground.z()) < 0.01);
  // The root's voxels are kept and lie in the lowest layer above the ground.
  const ex::Reach r =
      ex::distances(vox, graph, ground, scales.interval, Slicing::Geodesic, removed);
  REQUIRE(!r.sources.empty());
  for (const auto& [v, start] : r.sources) {
    CHECK(removed[v] == ex::kKept);
    CHECK(start < scales.interval);
  }
  // The layers' clusters link into a tree from the root's cluster, in the lowest layer, up
  // the stem's 1.5 m less the ground's band: children a layer above their parents.
  ex::Slices s =
      ex::cluster_layers(vox, graph, r, ground, scales.interval, Slicing::Geodesic, removed);
  ex::link_clusters(s);
  REQUIRE(s.root != ex::kNone);
  CHECK(s.clusters[s.root].layer == 0);
  for (const ex::Cluster& k : s.clusters)
    if (k.parent != ex::kNone) CHECK(k.layer == s.clusters[k.parent].layer + 1);
  INFO("layers " << ex::layer_count(s) << " of " << scales.interval);
  CHECK(static_cast<double>(ex::layer_count(s)) * scales.interval > 1.3);
  CHECK(static_cast<double>(ex::layer_count(s)) * scales.interval < 1.6);
}

TEST_CASE("skeletonize: a trunk shaded by whorls of limbs keeps its axis between them") {
  // Whorls of five horizontal limbs shade the trunk above them from the stations below, so
  // that shortest paths over its surface wind around it and layers of equal distance become
  // helices, whose sections lie to one side: with distances over the surface, 27 of this
  // trunk's 55 nodes between whorls lie more than 2 cm off its axis.
  const auto [c, truth] = scan_tree(R"(
    derivation length: 7
    axiom: !(0.32) F(1.6) T(0.62, 0.26)
    T(l, w) --> !(w) F(l) [ &(88) B(0.55, w*0.45) ] /(72) [ &(88) B(0.55, w*0.45) ] /(72) [ &(88) B(0.55, w*0.45) ] /(72) [ &(88) B(0.55, w*0.45) ] /(72) [ &(88) B(0.55, w*0.45) ] /(36) T(l*0.97, w*0.87)
    B(l, w) --> !(w) F(l) [ +(55) C(l*0.55, max(w*0.55, 0.005)) ] [ -(55) C(l*0.55, max(w*0.55, 0.005)) ] B(l*0.93, max(w*0.8, 0.005))
    C(l, w) --> !(w) F(l) C(l*0.85, max(w*0.8, 0.005))
  )");
  // The trunk's nodes at least 0.15 m from a whorl, below the last two.
  std::vector<double> whorls;
  for (const auto& n : truth.nodes)
    if (n.position.head<2>().norm() < 1e-9) whorls.push_back(n.position.z());
  std::sort(whorls.begin(), whorls.end());
  REQUIRE(whorls.size() > 5);
  const Tree t = extract_tree(c);
  std::size_t trunk = 0, off = 0;
  for (const auto& n : t.skeleton) {
    const double r = n.position.head<2>().norm(), z = n.position.z();
    if (r > 0.2 || z < 1.7 || z > whorls[whorls.size() - 2]) continue;
    if (std::any_of(whorls.begin(), whorls.end(), [&](double w) { return std::abs(z - w) < 0.15; }))
      continue;
    ++trunk;
    off += r > 0.02;
  }
  REQUIRE(trunk > 10);
  CHECK(off * 10 < trunk);
}

TEST_CASE("skeletonize: a limb cut by a gap in the scan is grown from its base across it") {
  // A limb leaves the stem at 45 degrees; 4 cm of it, 0.25 m out, hold no point, and a twig
  // from the stem's top touches its tip. Without a bridge across the gap, the limb beyond it
  // is reached through the twig and grows backwards, from its tip down to the gap.
  std::mt19937 rng(5);
  lsys::core::PointCloud c, limb;
  add_cylinder(c, {0, 0, 0}, {0, 0, 1.5}, 0.04, 0.006, 0.001, rng);
  const Vector3d base(0, 0, 0.5), d = Vector3d(1, 0, 1).normalized(), tip = base + d;
  add_cylinder(limb, base, tip, 0.025, 0.006, 0.001, rng);
  for (const auto& p : limb.points) {
    const double t = (p.cast<double>() - base).dot(d);
    if (t < 0.25 || t > 0.29) c.points.push_back(p);
  }
  add_cylinder(c, {0, 0, 1.5}, tip + Vector3d(0, 0, 0.03), 0.006, 0.006, 0.001, rng);
  const Tree t = extract_tree(c);
  std::size_t beyond = 0, backwards = 0;
  for (const auto& n : t.skeleton) {
    const Vector3d v = n.position - base;
    const double along = v.dot(d);
    if (n.parent < 0 || along < 0.35 || along > 0.9 || (v - along * d).norm() > 0.02) continue;
    ++beyond;
    backwards += (n.position - t.skeleton[static_cast<std::size_t>(n.parent)].position).dot(d) < 0;
  }
  CHECK(beyond > 10);
  CHECK(backwards == 0);
}

TEST_CASE("skeletonize: clouds with no tree in them are errors") {
  lsys::core::PointCloud c;
  CHECK_THROWS_WITH_AS(lsys::extract::skeletonize(c, {}), doctest::Contains("too few"),
                       lsys::core::CloudError);
  for (int i = 0; i < 50; ++i) c.points.emplace_back(1.f, 2.f, 3.f);
  CHECK_THROWS_WITH_AS(lsys::extract::skeletonize(c, {}), doctest::Contains("same position"),
                       lsys::core::CloudError);
  c.points.clear();
  for (double x = -1; x <= 1; x += 0.01)
    for (double y = -1; y <= 1; y += 0.01)
      c.points.emplace_back(x, y, 0.02 * std::sin(3 * x) * std::cos(2 * y));
  CHECK_THROWS_WITH_AS(lsys::extract::skeletonize(c, {}), doctest::Contains("only ground"),
                       lsys::core::CloudError);
}
