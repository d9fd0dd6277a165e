// The forester's measures of an extracted tree and its cylinder model, on a tree whose
// answers are worked out by hand: a vertical stem 3 long of radius 0.15 sampled as rings of
// points, with one limb from z = 2 to (0.5, 0, 2.25) of radius 0.05.
#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "lsys/extractor/measure.hpp"
#include "trees.hpp"

using namespace lsys;
using namespace lsys::extract;
using namespace lsys::test;

namespace {

constexpr double kStem = 0.15, kLimb = 0.05;

struct Scanned {
  Tree tree;
  core::PointCloud cloud;
};

Scanned stem_and_limb() {
  Scanned s;
  Tree& t = s.tree;
  t.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, kStem});
  std::size_t k = 0, fork = 0;
  for (int i = 1; i <= 30; ++i) {
    k = add(t, k, {0, 0, 0.1 * i}, kStem);
    if (i == 20) fork = k;
  }
  std::size_t c = fork;
  for (int i = 1; i <= 5; ++i) c = add(t, c, {0.1 * i, 0, 2 + 0.05 * i}, kLimb);
  build_topology(t);
  for (int z = 0; z < 300; ++z)
    for (int a = 0; a < 72; ++a) {
      const double phi = a * M_PI / 36;
      s.cloud.points.emplace_back(float(kStem * std::cos(phi)), float(kStem * std::sin(phi)),
                                  float(0.005 + 0.01 * z));
    }
  for (int i = 0; i <= 100; ++i)
    s.cloud.points.emplace_back(float(0.005 * i), 0.0f, float(2 + 0.0025 * i));
  for (std::uint32_t i = 0; i < s.cloud.points.size(); ++i) t.points.push_back(i);
  return s;
}

std::vector<std::string> lines_of(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> out;
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

}  // namespace

TEST_CASE("measure: DBH, height, crown and volume of a tree worked out by hand") {
  const Scanned s = stem_and_limb();
  const Measurements m = measure(s.tree, s.cloud);
  // The 10 rings at 1.255 ... 1.345 lie on a circle of radius 0.15: the fit is exact.
  REQUIRE(m.dbh.has_value());
  CHECK(*m.dbh == doctest::Approx(2 * kStem).epsilon(1e-4));
  CHECK(m.dbh_residual < 1e-5);
  CHECK(m.dbh_points == 10 * 72);
  CHECK(m.height == doctest::Approx(2.995).epsilon(1e-6));
  // The limb carries 0.559 of 3.559: far more than 2%, so the crown starts where it does.
  REQUIRE(m.crown_base.has_value());
  CHECK(*m.crown_base == doctest::Approx(2));
  // Seen from above the crown is the stem's circle and the limb out to x = 0.5: the hull of a
  // circle of radius r and a point at distance d is r sqrt(d² - r²) + r² (pi - acos(r / d));
  // the rings' 72-gon takes a little off.
  const double r = kStem, d = 0.5;
  const double hull = r * std::sqrt(d * d - r * r) + r * r * (M_PI - std::acos(r / d));
  CHECK(m.crown_projection_area == doctest::Approx(hull).epsilon(0.01));
  CHECK(m.crown_projection_area < hull);
  // A cylinder per edge: the stem's 30 of 0.1, the limb's 5 of sqrt(0.0125).
  CHECK(m.volume_trunk == doctest::Approx(M_PI * kStem * kStem * 3));
  CHECK(m.volume_branches == doctest::Approx(M_PI * kLimb * kLimb * 5 * std::sqrt(0.0125)));
  CHECK(m.volume_total == doctest::Approx(m.volume_trunk + m.volume_branches));
  REQUIRE(m.branch_count_by_order.size() == 1);
  CHECK(m.branch_count_by_order[0] == 1);
  REQUIRE(m.length_by_order.size() == 2);
  CHECK(m.length_by_order[0] == doctest::Approx(3));
  CHECK(m.length_by_order[1] == doctest::Approx(5 * std::sqrt(0.0125)));

  const nlohmann::ordered_json j = to_json(m);
  CHECK(j["dbh"]["value"].get<double>() == doctest::Approx(2 * kStem).epsilon(1e-4));
  CHECK(j["volume"]["trunk"].get<double>() == doctest::Approx(m.volume_trunk));
  CHECK(j["branch_count_by_order"]["value"]["1"] == 1);
  for (const auto& [key, value] : j.items()) CHECK(value.contains("method"));
}

TEST_CASE("measure: a stem shorter than breast height has no DBH") {
  Scanned s = stem_and_limb();
  for (Eigen::Vector3f& p : s.cloud.points) p.z() *= 0.4f;
  for (SkeletonNode& n : s.tree.skeleton) n.position.z() *= 0.4;
  CHECK_FALSE(measure(s.tree, s.cloud).dbh.has_value());
}

TEST_CASE("measure: the cylinder model in TreeQSM's layout") {
  const Scanned s = stem_and_limb();
  const std::vector<QsmCylinder> c = cylinders(s.tree);
  REQUIRE(c.size() == 35);
  // The stem first, one cylinder an edge, each the extension of the one before.
  for (std::size_t i = 0; i < 30; ++i) {
    CHECK(c[i].branch == 1);
    CHECK(c[i].branch_order == 0);
    CHECK(c[i].position_in_branch == i + 1);
    CHECK(c[i].parent == i);  // ids from 1; the first's parent is 0, the base
    CHECK(c[i].extension == (i + 1 < 30 ? i + 2 : 0));
    CHECK(c[i].radius == kStem);
    CHECK(c[i].length == doctest::Approx(0.1));
    CHECK((c[i].axis - Eigen::Vector3d::UnitZ()).norm() < 1e-9);
  }
  // The limb: its first cylinder's parent is the stem's 20th, which ends at z = 2.
  CHECK(c[30].parent == 20);
  CHECK(c[30].branch == 2);
  CHECK(c[30].branch_order == 1);
  CHECK((c[30].start - Eigen::Vector3d(0, 0, 2)).norm() < 1e-9);
  CHECK(c[34].extension == 0);

  const std::string path = (fresh_dir("qsm") / "qsm.csv").string();
  write_qsm_csv(c, path, [](const Eigen::Vector3d& p) -> Eigen::Vector3d {
    return p + Eigen::Vector3d(10, 0, 0);
  });
  const std::vector<std::string> lines = lines_of(path);
  REQUIRE(lines.size() == 36);  // the header and a row a cylinder
  CHECK(lines[0] ==
        "radius,length,start_x,start_y,start_z,axis_x,axis_y,axis_z,parent,extension,branch,"
        "branch_order,position_in_branch");
  CHECK(lines[1] == "0.15,0.1,10,0,0,0,0,1,0,2,1,0,1");
}

TEST_CASE("measure: one CSV row of the measures") {
  const Scanned s = stem_and_limb();
  const std::string path = (fresh_dir("measures") / "measures.csv").string();
  write_measurements_csv(measure(s.tree, s.cloud), "tree, one.xyz", path);
  const std::vector<std::string> lines = lines_of(path);
  REQUIRE(lines.size() == 2);
  CHECK(lines[0] ==
        "source,dbh,dbh_residual,dbh_height,buttress,height,crown_base,crown_projection_area,volume_total,"
        "volume_trunk,volume_branches,branch_count_by_order,length_by_order");
  CHECK(lines[1].rfind("\"tree, one.xyz\",0.3", 0) == 0);
  CHECK(lines[1].find(",1,3;") != std::string::npos);  // one branch of order 1; the stem's 3
}
