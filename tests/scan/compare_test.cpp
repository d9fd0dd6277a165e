// Cloud comparison on clouds built in code, with answers worked out by hand in the comments:
// identity, alignment, a horizontal stretch, known voxel and pixel overlaps, a known profile
// correlation and the undefined-correlation cases, robust feet, and the errors.
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "lsys/core/point_cloud.hpp"
#include "lsys/scan/compare.hpp"
#include "support.hpp"

namespace {

using Eigen::Vector3f;
using lsys::core::PointCloud;
using lsys::scan::CloudComparison;
using lsys::scan::compare_clouds;

// The stem: one point at (0, 0, k) for k = 0..25, so a cloud holding it (and nothing lower
// or higher) has its foot at the origin, a height of 25 and, as a reference, voxels of 1.
// Its points fill the voxels (0, 0, k): 26 voxels, one in each band 0..25.
std::vector<Vector3f> stem() {
  std::vector<Vector3f> p;
  for (int k = 0; k <= 25; ++k) p.emplace_back(0.f, 0.f, static_cast<float>(k));
  return p;
}

// One point at the centre of each unit cell [x0, x1) × [y0, y1) × [z0, z1).
void add_block(std::vector<Vector3f>& p, int x0, int x1, int y0, int y1, int z0, int z1) {
  for (int x = x0; x < x1; ++x)
    for (int y = y0; y < y1; ++y)
      for (int z = z0; z < z1; ++z)
        p.emplace_back(static_cast<float>(x) + 0.5f, static_cast<float>(y) + 0.5f,
                       static_cast<float>(z) + 0.5f);
}

PointCloud cloud(std::vector<Vector3f> points, Eigen::Vector3d origin = Eigen::Vector3d::Zero()) {
  PointCloud c;
  c.origin = origin;
  c.points = std::move(points);
  return c;
}

// A small tree: the stem and a crown block of 4 × 3 × 5 cells from z = 15 to 20. With fewer
// than 101 points, its 0.5th and 99.5th percentiles of z are its lowest and highest.
std::vector<Vector3f> tree() {
  std::vector<Vector3f> p = stem();
  add_block(p, -2, 2, -1, 2, 15, 20);
  return p;
}

void check_all_ones(const CloudComparison& c) {
  CHECK(c.height_ratio == 1);
  CHECK(c.crown_width_ratio == 1);
  CHECK(c.iou_3d == 1);
  CHECK(c.silhouette_iou.front == 1);
  CHECK(c.silhouette_iou.side == 1);
  CHECK(c.silhouette_iou.top == 1);
  CHECK(c.silhouette_iou.mean == 1);
  CHECK(c.profile_correlation == 1);
}

}  // namespace

TEST_CASE("compare clouds: a cloud against itself scores 1 everywhere") {
  const PointCloud c = cloud(tree());
  const CloudComparison r = compare_clouds(c, c);
  check_all_ones(r);
  CHECK(r.reference_height == 25);
  CHECK(r.voxel == 1);
  CHECK(r.reference_points == 26 + 60);
  CHECK(r.other_points == r.reference_points);
}

TEST_CASE("compare clouds: a cloud moved horizontally as a whole still scores 1 (alignment)") {
  // Moved by (0.375, -1.25) in its points and by far more in its origin: multiples of 1/8,
  // exact in floats, and not of the voxel, so unaligned voxels would differ.
  std::vector<Vector3f> moved = tree();
  for (Vector3f& p : moved) p += Vector3f(0.375f, -1.25f, 0);
  const PointCloud other = cloud(moved, {1000.5, -2000.25, 7});
  const lsys::scan::CloudShape s = lsys::scan::shape_of(other);
  CHECK(s.foot.x() == 0.375);  // the stem's foot, in the cloud's frame
  CHECK(s.foot.y() == -1.25);
  CHECK(s.foot.z() == 0);
  check_all_ones(compare_clouds(cloud(tree()), other));
}

TEST_CASE("compare clouds: stretched 2x in x and y, the crown is twice as wide, as tall") {
  std::vector<Vector3f> wide = tree();
  for (Vector3f& p : wide) p.head<2>() *= 2;
  const CloudComparison r = compare_clouds(cloud(tree()), cloud(wide));
  CHECK(r.height_ratio == 1);
  CHECK(r.crown_width_ratio == doctest::Approx(2).epsilon(1e-12));
  CHECK(r.iou_3d < 1);
}

TEST_CASE("compare clouds: crown width is the mean extent over 4 directions, above the foot") {
  // Above a tenth of the height (2.5): the stem's 23 points at x = y = 0 and the corners of a
  // square (±2, ±2) at z = 20; at most 50 points, so the 1st and 99th percentiles are the
  // extremes. Extents: 4 along x and y, 4√2 along the diagonals: a mean of 2 + 2√2. A flare
  // at z = 1, x = ±5, lies below the crown and does not count.
  std::vector<Vector3f> p = stem();
  for (float x : {-2.f, 2.f})
    for (float y : {-2.f, 2.f}) p.emplace_back(x, y, 20.f);
  p.emplace_back(-5.f, 0.f, 1.f);
  p.emplace_back(5.f, 0.f, 1.f);
  const lsys::scan::CloudShape s = lsys::scan::shape_of(cloud(p));
  CHECK(s.crown_width == doctest::Approx(2 + 2 * std::numbers::sqrt2).epsilon(1e-12));
  CHECK(s.foot.x() == 0);  // the slice z in [0, 1] holds x = 0, 0, -5, 5: median 0
  CHECK(s.height == 25);
}

TEST_CASE("compare clouds: two blocks with a known overlap give the exact IoUs") {
  // Both clouds: the stem (26 voxels, pixels: front 26, side 26, top 1) and a block at z 10
  // to 12, y 0 to 2: the reference's over x 1 to 4 (12 voxels), the other's over x 2 to 6
  // (16 voxels), sharing x 2 to 4 (8 voxels).
  std::vector<Vector3f> a = stem(), b = stem();
  add_block(a, 1, 4, 0, 2, 10, 12);
  add_block(b, 2, 6, 0, 2, 10, 12);
  const CloudComparison r = compare_clouds(cloud(a), cloud(b));
  REQUIRE(r.voxel == 1);
  CHECK(r.iou_3d == doctest::Approx((26.0 + 8) / (26 + 20)));  // 20: x 1 to 6
  // Front (x, z): blocks 6 and 8 pixels, sharing 4, together 10: (26 + 4) / (26 + 10).
  CHECK(r.silhouette_iou.front == doctest::Approx(30.0 / 36));
  // Side (y, z): both blocks cast the same 4 pixels, 2 of them on the stem's.
  CHECK(r.silhouette_iou.side == 1);
  // Top (x, y): the stem's (0, 0), blocks 6 and 8 sharing 4, together 10: 5 / 11.
  CHECK(r.silhouette_iou.top == doctest::Approx(5.0 / 11));
  CHECK(r.silhouette_iou.mean == doctest::Approx((30.0 / 36 + 1 + 5.0 / 11) / 3));
  CHECK(r.height_ratio == 1);
}

TEST_CASE("compare clouds: the height profiles' correlation") {
  // Profiles over bands 0..25: 1 (the stem) everywhere, plus 2 voxels in band 5 and 4 in
  // band 10 for the reference, 4 and 2 for the other. Without the stem's constant (which
  // does not change a correlation): x = 2, 4 and y = 4, 2 at bands 5, 10, 0 elsewhere; n 26.
  // Σx = Σy = 6, Σx² = Σy² = 20, Σxy = 16: r = (16 - 36/26) / (20 - 36/26) = 190 / 242.
  std::vector<Vector3f> a = stem(), b = stem();
  add_block(a, 1, 3, 0, 1, 5, 6);
  add_block(a, 1, 5, 0, 1, 10, 11);
  add_block(b, 1, 5, 0, 1, 5, 6);
  add_block(b, 1, 3, 0, 1, 10, 11);
  CHECK(compare_clouds(cloud(a), cloud(b)).profile_correlation ==
        doctest::Approx(190.0 / 242).epsilon(1e-12));
  // A band with more voxels in one and fewer in the other correlates negatively.
  std::vector<Vector3f> c = stem(), d = stem();
  add_block(c, 1, 5, 0, 1, 5, 6);
  add_block(d, 1, 5, 0, 1, 10, 11);
  // x = 4 at band 5 and y = 4 at band 10: (0 - 16/26) / (16 - 16/26) = -1 / 25.
  CHECK(compare_clouds(cloud(c), cloud(d)).profile_correlation ==
        doctest::Approx(-1.0 / 25).epsilon(1e-12));
}

TEST_CASE("compare clouds: flat profiles: both flat correlate 1, one flat 0") {
  const PointCloud line = cloud(stem());  // one voxel in every band
  CHECK(compare_clouds(line, line).profile_correlation == 1);
  std::vector<Vector3f> two = stem();  // two columns: two voxels in every band
  for (int k = 0; k <= 25; ++k) two.emplace_back(0.5f, 3.5f, static_cast<float>(k));
  CHECK(compare_clouds(line, cloud(two)).profile_correlation == 1);
  CHECK(compare_clouds(line, cloud(tree())).profile_correlation == 0);
  CHECK(compare_clouds(cloud(tree()), line).profile_correlation == 0);
}

TEST_CASE("compare clouds: a few stray points do not move the foot or the top") {
  // 146 points and 2 strays: the 0.5th percentile is the second lowest z (rank
  // round(0.735)), the 99.5th the second highest (rank round(146.265) of 0..147).
  std::vector<Vector3f> p = stem();
  add_block(p, -3, 3, -2, 2, 15, 20);
  p.emplace_back(7.f, 7.f, -10.f);
  p.emplace_back(-7.f, 7.f, 60.f);
  const lsys::scan::CloudShape s = lsys::scan::shape_of(cloud(p));
  CHECK(s.foot == Eigen::Vector3d::Zero());
  CHECK(s.height == 25);
}

TEST_CASE("compare clouds: empty clouds and a flat reference are errors that name the cloud") {
  const PointCloud empty;
  const PointCloud flat = cloud({{0, 0, 1}, {1, 0, 1}, {0, 1, 1}});
  const PointCloud c = cloud(tree());
  CHECK_THROWS_WITH_AS(compare_clouds(empty, c, "a.xyz", "b.xyz"), "a.xyz: no points to compare",
                       lsys::scan::CompareError);
  CHECK_THROWS_WITH_AS(compare_clouds(c, empty, "a.xyz", "b.xyz"), "b.xyz: no points to compare",
                       lsys::scan::CompareError);
  CHECK_THROWS_WITH_AS(compare_clouds(flat, c, "flat.xyz", "b.xyz"),
                       doctest::Contains("flat.xyz: the cloud has no height"),
                       lsys::scan::CompareError);
  // A flat other cloud is measurable: it has no height, so its ratio is 0.
  CHECK(compare_clouds(c, flat).height_ratio == 0);
}

TEST_CASE("compare clouds: the JSON has every measure, non-finite ones as null") {
  const PointCloud line = cloud(stem());  // no crown width: the ratio is 0 / 0
  const nlohmann::json j = nlohmann::json::parse(to_json(compare_clouds(line, line)));
  for (const char* key : {"height_ratio", "crown_width_ratio", "iou_3d", "silhouette_iou",
                          "profile_correlation", "height", "crown_width", "voxel", "points"})
    CHECK_MESSAGE(j.contains(key), key);
  CHECK(j["crown_width_ratio"].is_null());
  CHECK(j["iou_3d"] == 1.0);
  CHECK(j["silhouette_iou"]["mean"] == 1.0);
  CHECK(j["height"]["reference"] == 25.0);
  CHECK(j["points"]["other"] == 26);
}
