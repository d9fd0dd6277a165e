// lsys::core::Skeleton CSV reading/writing, structural helpers, and the comparison metrics.
// Expected values are derived in the comments beside them.
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "lsys/skeleton/compare.hpp"
#include "lsys/skeleton/skeleton.hpp"

namespace fs = std::filesystem;
using namespace lsys::skeleton;

namespace {

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() /
             ("lsys-skeleton-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

// The message of the SkeletonError that reading `text` raises ("" when it reads).
std::string read_error(const fs::path& p, const std::string& text) {
  spit(p, text);
  try {
    read_csv(p.string());
  } catch (const SkeletonError& e) {
    return e.what();
  }
  return "";
}

lsys::core::SkeletonNode node(std::int64_t id, std::int64_t parent, double x, double y, double z,
                              double r) {
  return lsys::core::SkeletonNode{id, parent, Eigen::Vector3d(x, y, z), r};
}

// A straight 1 m stem along z, 10 edges of 0.1 m, offset `dx` in x, radius `r`.
lsys::core::Skeleton stem(double dx, double r) {
  lsys::core::Skeleton s;
  for (int i = 0; i <= 10; ++i) s.nodes.push_back(node(i, i - 1, dx, 0, 0.1 * i, r));
  return s;
}

// A 1 m stem along z ending in a fork with arms of 1 m along +x and -x (`both` false: only
// +x), radius 0.05.
lsys::core::Skeleton y_fork(bool both) {
  lsys::core::Skeleton s;
  s.nodes.push_back(node(0, -1, 0, 0, 0, 0.05));
  s.nodes.push_back(node(1, 0, 0, 0, 1, 0.05));
  s.nodes.push_back(node(2, 1, 1, 0, 1, 0.05));
  if (both) s.nodes.push_back(node(3, 1, -1, 0, 1, 0.05));
  return s;
}

// What comparing a skeleton with itself must give, whatever its shape.
void check_perfect(const Comparison& c) {
  CHECK(c.recall == 1);
  CHECK(c.precision == 1);
  CHECK(c.chamfer < 1e-12);
  CHECK(c.hausdorff < 1e-12);
  REQUIRE(c.radius_median.has_value());
  CHECK(*c.radius_median < 1e-12);
  CHECK(c.fork_recall == 1);
  CHECK(c.fork_precision == 1);
}

}  // namespace

TEST_CASE("skeleton: CSV round trip") {
  TempDir dir("roundtrip");
  lsys::core::Skeleton s;
  // Awkward numbers: they must come back bit for bit. Two roots (0 and 10).
  s.nodes.push_back(node(0, -1, 0.1, 1.0 / 3, -2.5e-300, 0.07));
  s.nodes.push_back(node(5, 0, 1e20, -0.0, 123456.789, 1.0 / 7));
  s.nodes.push_back(node(2, 5, 3, 4, 5, 0));
  s.nodes.push_back(node(10, -1, -1, -2, -3, 5e-324));
  s.nodes.push_back(node(11, 10, 0.30000000000000004, 2, 3, 0.5));
  fs::path p = dir.path / "s.csv";
  write_csv(s, p.string());
  // No temporary is left beside the file.
  CHECK(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()) == 1);
  lsys::core::Skeleton r = read_csv(p.string());
  REQUIRE(r.nodes.size() == s.nodes.size());
  for (std::size_t i = 0; i < s.nodes.size(); ++i) {
    CHECK(r.nodes[i].id == s.nodes[i].id);
    CHECK(r.nodes[i].parent == s.nodes[i].parent);
    for (int k = 0; k < 3; ++k) CHECK(r.nodes[i].position[k] == s.nodes[i].position[k]);
    CHECK(r.nodes[i].radius == s.nodes[i].radius);
  }
  // Writing what was read gives the same bytes.
  fs::path q = dir.path / "t.csv";
  write_csv(r, q.string());
  std::ifstream a(p), b(q);
  std::string ta((std::istreambuf_iterator<char>(a)), {}),
      tb((std::istreambuf_iterator<char>(b)), {});
  CHECK(ta == tb);
  CHECK(ta.rfind("node_id,parent_id,x,y,z,radius\n0,,", 0) == 0);

  // PypeTree's header name, CRLF line ends and blank lines are accepted.
  spit(p, "node_id,parent_node_id,x,y,z,radius\r\n0,,0,0,0,1\r\n\r\n1,0,0,0,1,0.5\r\n");
  r = read_csv(p.string());
  REQUIRE(r.nodes.size() == 2);
  CHECK(r.nodes[1].parent == 0);
  CHECK(r.nodes[1].radius == 0.5);

  // A skeleton that could not be read back is not written.
  lsys::core::Skeleton bad;
  bad.nodes.push_back(node(1, 7, 0, 0, 0, 1));
  CHECK_THROWS_AS(write_csv(bad, (dir.path / "bad.csv").string()), SkeletonError);
  CHECK_FALSE(fs::exists(dir.path / "bad.csv"));
}

TEST_CASE("skeleton: malformed files name the file and line") {
  TempDir dir("malformed");
  fs::path p = dir.path / "m.csv";
  const std::string h = "node_id,parent_id,x,y,z,radius\n";
  struct Case {
    const char* what;
    std::string text;
    int line;
    const char* words;
  };
  const Case cases[] = {
      {"empty file", "", 1, "missing header"},
      {"bad header", "id,parent,x,y,z,r\n0,,0,0,0,1\n", 1, "bad header"},
      {"headerless", "0,,0,0,0,1\n", 1, "bad header"},
      {"too few fields", h + "0,,0,0,0,1\n1,0,0,0,1\n", 3, "5 fields"},
      {"too many fields", h + "0,,0,0,0,1,9\n", 2, "7 fields"},
      {"non-numeric x", h + "0,,0,0,0,1\n1,0,abc,0,1,1\n", 3, "x 'abc' is not a number"},
      {"trailing junk", h + "0,,0,0,0.5m,1\n", 2, "z '0.5m' is not a number"},
      {"empty radius", h + "0,,0,0,0,\n", 2, "radius '' is not a number"},
      {"infinite", h + "0,,0,inf,0,1\n", 2, "not finite"},
      {"nan", h + "0,,0,0,0,nan\n", 2, "not finite"},
      {"negative radius", h + "0,,0,0,0,-1\n", 2, "negative"},
      {"non-integer id", h + "0,,0,0,0,1\n1.5,0,0,0,1,1\n", 3, "node_id '1.5' is not an integer"},
      {"non-integer parent", h + "0,,0,0,0,1\n1,x,0,0,1,1\n", 3, "parent_id 'x'"},
      {"duplicate id", h + "0,,0,0,0,1\n1,0,0,0,1,1\n1,0,0,0,2,1\n", 4, "duplicate node id 1"},
      {"missing parent", h + "0,,0,0,0,1\n1,0,0,0,1,1\n2,9,0,0,2,1\n", 4, "does not exist"},
      // 1 -> 2 -> 1: the walk from node 1 meets node 1 again, on line 3.
      {"cycle", h + "0,,0,0,0,1\n1,2,0,0,1,1\n2,1,0,0,2,1\n", 3, "cycle"},
      {"self parent", h + "0,,0,0,0,1\n1,0,0,0,1,1\n2,2,0,0,2,1\n", 4, "cycle"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    std::string e = read_error(p, c.text);
    INFO(e);
    CHECK(e.find(p.string() + ":" + std::to_string(c.line) + ": ") == 0);
    CHECK(e.find(c.words) != std::string::npos);
  }
  CHECK_THROWS_AS(read_csv((dir.path / "absent.csv").string()), SkeletonError);
}

TEST_CASE("skeleton: helpers") {
  lsys::core::Skeleton y = y_fork(true);
  auto c = children(y);
  CHECK(c[0] == std::vector<std::size_t>{1});
  CHECK(c[1] == std::vector<std::size_t>{2, 3});
  CHECK(forks(y) == std::vector<std::size_t>{1});
  CHECK(fork_degree(y, 1) == 2);
  CHECK(fork_degree(y, 2) == 0);
  CHECK(total_length(y) == doctest::Approx(3));  // three 1 m edges
  // 3 m at step 0.03: each edge in ceil(1 / 0.03) = 34 pieces, plus 4 node samples.
  std::vector<Sample> s = resample(y, 0.03);
  CHECK(s.size() == 3 * 34 + 4);
  double sum = 0;
  for (const Sample& x : s) {
    sum += x.length;
    CHECK(x.length <= 0.03);
  }
  CHECK(sum == doctest::Approx(3));
  // The first sample: the middle of the first piece of edge 0 -> 1.
  CHECK(s[0].position.z() == doctest::Approx(0.5 / 34));
  CHECK(s[0].edge == 1);
  // An edge's samples carry its child node's radius (the segment ending there), not the
  // parent's: radius 1 at the root, 0.25 at the tip.
  lsys::core::Skeleton t;
  t.nodes.push_back(node(0, -1, 0, 0, 0, 1));
  t.nodes.push_back(node(1, 0, 0, 0, 1, 0.25));
  s = resample(t, 0.5);
  REQUIRE(s.size() == 4);
  CHECK(s[0].radius == 0.25);
  CHECK(s[1].radius == 0.25);
  CHECK(s[2].radius == 1);
  CHECK_THROWS_AS(resample(t, 0), SkeletonError);
  lsys::core::Skeleton loop;
  loop.nodes.push_back(node(0, 1, 0, 0, 0, 1));
  loop.nodes.push_back(node(1, 0, 0, 0, 1, 1));
  CHECK_THROWS_AS(children(loop), SkeletonError);
}

TEST_CASE("skeleton: compare with itself is perfect") {
  // A Y fork and a K fork (node 5 with children 6, 7, 8), two roots.
  lsys::core::Skeleton s = y_fork(true);
  s.nodes.push_back(node(4, -1, 5, 0, 0, 0.15));
  s.nodes.push_back(node(5, 4, 5, 0, 1, 0.01));
  s.nodes.push_back(node(6, 5, 6, 0, 2, 0.008));
  s.nodes.push_back(node(7, 5, 4, 0, 2, 0.008));
  s.nodes.push_back(node(8, 5, 5, 1, 2, 0.3));
  Comparison c = compare(s, s, 0.01);
  check_perfect(c);
  CHECK(c.matched_forks == 2);
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t k = 0; k < 3; ++k) {
      // One Y (node 1) and one K (node 5), each matched to itself.
      CHECK(c.fork_confusion[r][k] == (r == k && r < 2 ? 1u : 0u));
    }
  }
  CHECK(c.length_ratio == 1);
  CHECK(c.truth_nodes == 9);
  CHECK(c.other_nodes == 9);
  // Tapering along edges, every diameter class is populated (0.016, 0.02-0.1, 0.1, 0.3,
  // 0.6 m diameters) and exact.
  c = compare(s, s, 0.01, 0, lsys::core::Radii::Taper);
  check_perfect(c);
  for (const DiameterClass& d : c.by_diameter) {
    INFO(d.name);
    CHECK(d.count > 0);
    REQUIRE(d.median.has_value());
    CHECK(*d.median < 1e-12);
  }
}

TEST_CASE("skeleton: radii of segments step at forks; tapering radii do not") {
  // An arm of radius 0.05 from a fork on a trunk of radius 0.1, as `scan --truth` writes it
  // (the fork node has the trunk's radius); the other side has the arm's radius all along.
  lsys::core::Skeleton truth;
  truth.nodes.push_back(node(0, -1, 0, 0, 1, 0.1));
  truth.nodes.push_back(node(1, 0, 0, 0, 2, 0.05));
  lsys::core::Skeleton other;
  other.nodes.push_back(node(0, -1, 0, 0, 1, 0.1));
  for (int k = 1; k <= 10; ++k) other.nodes.push_back(node(k, k - 1, 0, 0, 1 + 0.1 * k, 0.05));
  Comparison c = compare(truth, other, 0.01);
  REQUIRE(c.radius_median.has_value());
  CHECK(*c.radius_median < 1e-12);
  // Read as tapering, the truth narrows from 0.1 to 0.05 along the arm, r(t) = 0.1 - 0.05 t,
  // and the other side is 0.05 beyond its first edge: off by 0.05 (1 - t) / r(t), which is
  // 1/3 at the middle.
  c = compare(truth, other, 0.01, 0, lsys::core::Radii::Taper);
  REQUIRE(c.radius_median.has_value());
  CHECK(*c.radius_median == doctest::Approx(1.0 / 3).epsilon(0.03));
}

TEST_CASE("skeleton: compare a stem shifted 5 mm sideways") {
  lsys::core::Skeleton truth = stem(0, 0.05), other = stem(0.005, 0.05);
  // Every point of either stem is exactly 5 mm from the other's segment (the stems are
  // parallel, with ends at the same heights), so every distance is 0.005.
  Comparison c = compare(truth, other, 0.01);
  CHECK(c.chamfer == doctest::Approx(0.005));
  CHECK(c.hausdorff == doctest::Approx(0.005));
  CHECK(c.recall == 1);
  CHECK(c.precision == 1);
  CHECK(c.length_ratio == doctest::Approx(1));
  REQUIRE(c.radius_median.has_value());
  CHECK(*c.radius_median == doctest::Approx(0).scale(1));
  // At 4 mm nothing is within tolerance; the metrics of distance do not change.
  c = compare(truth, other, 0.004);
  CHECK(c.recall == 0);
  CHECK(c.precision == 0);
  CHECK(c.chamfer == doctest::Approx(0.005));
  CHECK(c.hausdorff == doctest::Approx(0.005));
  CHECK_FALSE(c.radius_median.has_value());  // no truth sample matched
}

TEST_CASE("skeleton: compare radii scaled by 1.2") {
  // Radius 0.015 (diameter 3 cm, class 2-5cm) against 0.018: |0.018 - 0.015| / 0.015 = 0.2
  // at every sample.
  Comparison c = compare(stem(0, 0.015), stem(0, 0.018), 0.01);
  REQUIRE(c.radius_median.has_value());
  CHECK(*c.radius_median == doctest::Approx(0.2));
  CHECK(c.by_diameter[0].count == 0);
  CHECK(c.by_diameter[1].name == "2-5cm");
  // 1 m at step 0.005: 10 edges of ceil(0.1 / 0.005) = 20 pieces (up to rounding: 20 or 21).
  CHECK(c.by_diameter[1].count >= 200);
  CHECK(c.by_diameter[1].count <= 210);
  REQUIRE(c.by_diameter[1].median.has_value());
  CHECK(*c.by_diameter[1].median == doctest::Approx(0.2));
  CHECK(c.recall == 1);
  CHECK(c.chamfer < 1e-12);
}

TEST_CASE("skeleton: compare a Y fork with one arm removed") {
  lsys::core::Skeleton truth = y_fork(true), other = y_fork(false);
  double tol = 0.01;
  Comparison c = compare(truth, other, tol);
  // Truth: 3 m. The removed -x arm at distance s from the fork is s from the other skeleton
  // (its nearest point is the fork). Pieces are 1 / ceil(1 / 0.005) = 0.005 long with
  // samples at s = 0.0025, 0.0075, 0.0125...: two (0.01 m) within tol. Recall =
  // (2 + 0.01) / 3 = 0.67. The other lies on the truth: precision 1.
  CHECK(c.recall == doctest::Approx(2.01 / 3));
  CHECK(c.precision == 1);
  // Truth to other: mean over 3 m of the distance, which is 0 on 2 m and s on the removed
  // metre: (integral of s from 0 to 1 = 1/2) / 3 = 1/6 (the midpoint rule is exact for a
  // linear function). Other to truth: 0. Chamfer = (1/6 + 0) / 2 = 1/12.
  CHECK(c.chamfer == doctest::Approx(1.0 / 12));
  // The removed tip, a node sample, is 1 m from the fork.
  CHECK(c.hausdorff == doctest::Approx(1));
  // The truth's only fork has no partner; the other has no fork at all (vacuously 1).
  CHECK(c.truth_forks == 1);
  CHECK(c.other_forks == 0);
  CHECK(c.fork_recall == 0);
  CHECK(c.fork_precision == 1);
  CHECK(c.length_ratio == doctest::Approx(2.0 / 3));
  // Swapped, recall and precision swap.
  Comparison d = compare(other, truth, tol);
  CHECK(d.precision == doctest::Approx(2.01 / 3));
  CHECK(d.recall == 1);
  CHECK(d.chamfer == doctest::Approx(c.chamfer));
  CHECK(d.fork_precision == 0);
  CHECK(d.fork_recall == 1);
  CHECK(d.length_ratio == doctest::Approx(1.5));
}

TEST_CASE("skeleton: a K fork against a Y fork") {
  lsys::core::Skeleton y = y_fork(true);
  lsys::core::Skeleton k = y;
  k.nodes.push_back(node(4, 1, 0, 1, 1, 0.05));  // a third arm along +y
  Comparison c = compare(k, y, 0.01);
  // The forks coincide: matched, truth type K, other type Y.
  CHECK(c.fork_recall == 1);
  CHECK(c.fork_precision == 1);
  CHECK(c.fork_confusion[1][0] == 1);
  std::size_t total = 0;
  for (const auto& row : c.fork_confusion) {
    for (std::size_t n : row) total += n;
  }
  CHECK(total == 1);
  // Five arms: an N fork.
  k.nodes.push_back(node(5, 1, 0, -1, 1, 0.05));
  k.nodes.push_back(node(6, 1, 0, 0, 2, 0.05));
  c = compare(k, y, 0.01);
  CHECK(c.fork_confusion[2][0] == 1);
  // Forks match within the truth fork's radius (0.05) when it is larger than tol, and not
  // farther.
  lsys::core::Skeleton moved = y;
  for (lsys::core::SkeletonNode& n : moved.nodes) n.position.x() += 0.04;
  c = compare(y, moved, 0.01);
  CHECK(c.matched_forks == 1);
  for (lsys::core::SkeletonNode& n : moved.nodes) n.position.x() += 0.02;
  c = compare(y, moved, 0.01);
  CHECK(c.matched_forks == 0);
  CHECK(c.fork_recall == 0);
}

TEST_CASE("skeleton: thick-branch recall and the thicker half's radius error") {
  // A trunk of radius 0.05 with a thick arm (0.05) and a thin one (0.005); the other side
  // finds the trunk and the thick arm, with radii 10% too large on the thick parts.
  lsys::core::Skeleton truth;
  truth.nodes.push_back(node(0, -1, 0, 0, 0, 0.05));
  truth.nodes.push_back(node(1, 0, 0, 0, 1, 0.05));
  truth.nodes.push_back(node(2, 1, 1, 0, 1, 0.05));
  truth.nodes.push_back(node(3, 1, 0, 0, 2, 0.005));
  lsys::core::Skeleton other;
  other.nodes.push_back(node(0, -1, 0, 0, 0, 0.055));
  other.nodes.push_back(node(1, 0, 0, 0, 1, 0.055));
  other.nodes.push_back(node(2, 1, 1, 0, 1, 0.055));
  Comparison c = compare(truth, other, 0.01, 0.05);
  CHECK(c.recall == doctest::Approx(2.01 / 3).epsilon(0.01));
  CHECK(c.thick_recall == doctest::Approx(1));
  // The fork has one thick child only: no thick forks, so a thick fork recall of 1.
  CHECK(c.thick_truth_forks == 0);
  CHECK(c.thick_fork_recall == 1);
  REQUIRE(c.radius_median_thicker_half.has_value());
  CHECK(*c.radius_median_thicker_half == doctest::Approx(0.1));
  // At 5 mm both arms are thick: a thick fork, which the other side (no fork) misses.
  c = compare(truth, other, 0.01, 0.005);
  CHECK(c.thick_truth_forks == 1);
  CHECK(c.thick_fork_recall == 0);
  CHECK_THROWS_AS(compare(truth, other, 0.01, -1), SkeletonError);
}

TEST_CASE("skeleton: JSON report") {
  Comparison c = compare(y_fork(true), y_fork(false), 0.01);
  nlohmann::json j = nlohmann::json::parse(to_json(c));
  std::set<std::string> keys;
  for (auto it = j.begin(); it != j.end(); ++it) keys.insert(it.key());
  CHECK(keys == std::set<std::string>{"tolerance", "recall", "precision", "chamfer", "hausdorff",
                                      "radius_error", "fork_recall", "fork_precision",
                                      "fork_confusion", "thick", "length_ratio", "nodes"});
  CHECK(j["thick"]["min_diameter"] == 0);
  CHECK(j["thick"]["recall"] == j["recall"]);
  CHECK(j["tolerance"] == 0.01);
  CHECK(j["recall"].get<double>() == doctest::Approx(2.01 / 3));
  CHECK(j["radius_error"]["median"].get<double>() == doctest::Approx(0).scale(1));
  REQUIRE(j["radius_error"]["by_diameter"].size() == 5);
  // Radius 0.05: diameter 10 cm, class 10-20cm; the others are empty.
  CHECK(j["radius_error"]["by_diameter"][3]["class"] == "10-20cm");
  CHECK(j["radius_error"]["by_diameter"][3]["count"].get<int>() > 0);
  CHECK(j["radius_error"]["by_diameter"][0]["count"] == 0);
  CHECK(j["radius_error"]["by_diameter"][0]["median"].is_null());
  for (const char* r : {"Y", "K", "N"}) {
    for (const char* k : {"Y", "K", "N"}) CHECK(j["fork_confusion"][r][k] == 0);
  }
  CHECK(j["nodes"]["truth"] == 4);
  CHECK(j["nodes"]["other"] == 3);
  CHECK(j["length_ratio"].get<double>() == doctest::Approx(2.0 / 3));
}

TEST_CASE("skeleton: the PypeTree model compares perfectly with itself") {
  const fs::path p = "/work/shared/data/pypetree-artificial-model.csv";
  if (!fs::exists(p)) {
    MESSAGE("skipped: ", p.string(), " is absent");
    return;
  }
  lsys::core::Skeleton s = read_csv(p.string());
  CHECK(s.nodes.size() == 256);
  Comparison c = compare(s, s, 0.01);
  check_perfect(c);
  CHECK(c.length_ratio == 1);
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t k = 0; k < 3; ++k) {
      if (r != k) CHECK(c.fork_confusion[r][k] == 0);
    }
  }
  CHECK(c.matched_forks == forks(s).size());
}
