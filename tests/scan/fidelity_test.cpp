// Fidelity: a program scored against the scan of its own regrowth scores 1, wherever the
// reference lies; seeds reach the derivation; the scan's resolution follows the tree's size;
// bad references and options fail before any regrowth.
#include <cmath>
#include <numbers>
#include <string>

#include <nlohmann/json.hpp>

#include "lsys/core/point_cloud.hpp"
#include "lsys/scan/compare.hpp"
#include "lsys/scan/fidelity.hpp"
#include "support.hpp"

namespace {

using lsys::core::PointCloud;
using lsys::scan::Fidelity;
using lsys::scan::FidelityOptions;

// A small deterministic tree, about 1.6 × s metres tall.
const char* const kTree = R"(define s = 1
derivation length: 4
axiom: A(1)
A(l) --> !(0.12*l*s) F(l*s) [ +(35) A(l*0.6) ] [ -(35) /(90) A(l*0.6) ]
)";

// The same with a random choice at every A.
const char* const kRandomTree = R"(derivation length: 5
axiom: A(1)
A(l) --> !(0.1*l) F(l) [ +(35) A(l*0.6) ] [ -(35) /(90) A(l*0.6) ] : 0.5
A(l) --> !(0.1*l) F(l) [ &(60) A(l*0.5) ] /(137) A(l*0.8) : 0.5
)";

lsys::ir::Program tree(double s = 1) {
  lsys::CompileOptions o;
  o.defines = {{"s", s}};
  return lsys::test::compile_ok(kTree, o);
}

FidelityOptions options(std::vector<std::uint64_t> seeds) {
  FidelityOptions o;
  o.seeds = std::move(seeds);
  o.threads = 2;
  return o;
}

}  // namespace

TEST_CASE("fidelity: a program against its own regrown scan scores 1 for every seed") {
  const lsys::ir::Program p = tree();
  const FidelityOptions o = options({1, 2, 3});
  PointCloud reference = lsys::scan::regrown_scan(p, 1, o);
  REQUIRE(reference.points.size() > 1000);
  // The reference anywhere: alignment finds its foot.
  reference.origin = {523000.5, 4180000.25, 312};
  const Fidelity f = lsys::scan::fidelity(p, reference, o);
  REQUIRE(f.seeds.size() == 3);
  for (const lsys::scan::SeedFidelity& s : f.seeds) {
    CHECK(s.comparison.iou_3d == 1);
    CHECK(s.comparison.silhouette_iou.mean == 1);
    CHECK(s.comparison.height_ratio == 1);
  }
  CHECK(f.seeds[2].seed == 3);
  CHECK(f.mean.iou_3d == 1);
  CHECK(f.mean.profile_correlation == 1);
  CHECK(f.mean.other_points == reference.points.size());
}

TEST_CASE("fidelity: the seed drives the derivation, and the mean is over the seeds") {
  const lsys::ir::Program p = lsys::test::compile_ok(kRandomTree);
  const FidelityOptions o = options({7, 8});
  const PointCloud reference = lsys::scan::regrown_scan(p, 7, o);
  const Fidelity f = lsys::scan::fidelity(p, reference, o);
  REQUIRE(f.seeds.size() == 2);
  CHECK(f.seeds[0].comparison.iou_3d == 1);
  CHECK(f.seeds[1].comparison.iou_3d < 1);
  CHECK(f.mean.iou_3d == doctest::Approx((1 + f.seeds[1].comparison.iou_3d) / 2));
}

TEST_CASE("fidelity: a taller tree than the reference scores a height ratio above 1") {
  const FidelityOptions o = options({1});
  const PointCloud reference = lsys::scan::regrown_scan(tree(1), 1, o);
  const Fidelity f = lsys::scan::fidelity(tree(1.5), reference, o);
  CHECK(f.mean.height_ratio == doctest::Approx(1.5).epsilon(0.05));
  CHECK(f.mean.crown_width_ratio == doctest::Approx(1.5).epsilon(0.05));
  CHECK(f.mean.iou_3d < 0.8);
}

TEST_CASE("fidelity: the scan puts 20 rays across a voxel at the stations' distance") {
  // A mesh whose box is [-0.1, 0.1]² × [0, 1]: the stations are 2.5 × half the box's
  // diagonal (0.1√2) + half the height = 0.8536 from its axis, a voxel is 1 / 25 = 0.04, and
  // the step 0.04 / (20 × 0.8536) radians = 0.13425°.
  lsys::mesh::Mesh m;
  m.positions = {-0.1f, -0.1f, 0, 0.1f, 0.1f, 1, 0.1f, -0.1f, 0.5f};
  m.normals = {0, 0, 1, 0, 0, 1, 0, 0, 1};
  m.colors = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  m.indices = {0, 1, 2};
  lsys::scan::ScanOptions o;
  const double distance = 2.5 * 0.1 * std::sqrt(2.0) + 0.5;
  CHECK(lsys::scan::fidelity_angular_step(m, o) ==
        doctest::Approx(0.04 / (20 * distance) * 180 / std::numbers::pi).epsilon(1e-6));
  CHECK(lsys::scan::fidelity_angular_step(m, o) == doctest::Approx(0.13425).epsilon(1e-4));
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};  // flat
  CHECK_THROWS_AS(lsys::scan::fidelity_angular_step(m, o), lsys::scan::ScanError);
}

TEST_CASE("fidelity: the regrown tree is scanned where the program grows it, from the origin") {
  const PointCloud c = lsys::scan::regrown_scan(tree(), 1, options({1}));
  REQUIRE(c.points.size() > 1000);
  const lsys::scan::CloudShape s = lsys::scan::shape_of(c);
  CHECK(s.foot.norm() < s.height / lsys::scan::kVoxelsPerHeight);
  CHECK(s.height == doctest::Approx(1.6).epsilon(0.15));
}

TEST_CASE("fidelity: bad references and options fail before any regrowth") {
  const lsys::ir::Program p = tree();
  PointCloud flat;
  flat.points = {{0, 0, 0}, {1, 0, 0}};
  CHECK_THROWS_WITH_AS(lsys::scan::fidelity(p, flat, {}, "flat.xyz"),
                       doctest::Contains("flat.xyz: the cloud has no height"),
                       lsys::scan::CompareError);
  PointCloud line;
  line.points = {{0, 0, 0}, {0, 0, 1}};
  CHECK_THROWS_AS(lsys::scan::fidelity(p, line, options({})), lsys::scan::FidelityError);
  FidelityOptions none = options({1});
  none.stations = 0;
  CHECK_THROWS_WITH_AS(lsys::scan::fidelity(p, line, none), doctest::Contains("stations"),
                       lsys::scan::FidelityError);
  // A program that draws nothing has nothing to scan.
  const lsys::ir::Program empty = lsys::test::compile_ok("axiom: A\n");
  CHECK_THROWS_WITH_AS(lsys::scan::fidelity(empty, line, options({4})),
                       doctest::Contains("seed 4: "), lsys::scan::FidelityError);
}

TEST_CASE("fidelity: the JSON has one comparison per seed and their mean") {
  const lsys::ir::Program p = tree();
  const FidelityOptions o = options({1, 2});
  const PointCloud reference = lsys::scan::regrown_scan(p, 1, o);
  const nlohmann::json j = nlohmann::json::parse(to_json(lsys::scan::fidelity(p, reference, o)));
  REQUIRE(j["seeds"].size() == 2);
  CHECK(j["seeds"][1]["seed"] == 2);
  CHECK(j["seeds"][0]["iou_3d"] == 1.0);
  CHECK(j["seeds"][0]["silhouette_iou"]["front"] == 1.0);
  CHECK(j["mean"]["iou_3d"] == 1.0);
  CHECK(j["mean"].contains("profile_correlation"));
}
