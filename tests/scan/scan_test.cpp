// The virtual scanner: hits on a known cylinder, occlusion, noise spread, drop-out rate,
// determinism across threads, the truth skeleton of a small tree and the writers.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <numbers>
#include <sstream>

#include "lsys/core/point_cloud.hpp"
#include "lsys/grow/grow.hpp"
#include "lsys/scan/scan.hpp"
#include "lsys/turtle/skeleton.hpp"
#include "lsys/turtle/turtle.hpp"
#include "scan/scene.hpp"
#include "support.hpp"

namespace {

using Eigen::Vector3d;
using lsys::mesh::Mesh;
using lsys::scan::Cloud;
using lsys::scan::ScanOptions;
using lsys::test::add_box;
using lsys::test::add_cylinder;
using lsys::test::add_quad;

// The quad y = 0, x in [-1, 1], z in [0, 2]: station 0 looks at it from -Y.
Mesh quad() {
  Mesh m;
  add_quad(m, 0, -1, 1, 0, 2);
  return m;
}

Vector3d point(const Cloud& c, std::size_t i) {
  return {c.xyz[3 * i], c.xyz[3 * i + 1], c.xyz[3 * i + 2]};
}

ScanOptions one_station(double step = 0.1) {
  ScanOptions o;
  o.stations = 1;
  o.angular_step_deg = step;
  o.threads = 2;
  return o;
}

}  // namespace

TEST_CASE("scan: stations sit on a circle around the box, outside it, at the documented height") {
  Mesh m;
  add_cylinder(m, 0, 0, 0.1, 0, 1, 64);
  ScanOptions o;
  o.stations = 4;
  const auto s = lsys::scan::station_positions(m, o);
  REQUIRE(s.size() == 4);
  // Horizontal radius: half the diagonal of the 0.2 x 0.2 footprint; height 1.
  const double d = 2.5 * std::hypot(0.2, 0.2) / 2 + 0.5;
  for (const Vector3d& p : s) {
    CHECK(std::hypot(p.x(), p.y()) == doctest::Approx(d).epsilon(1e-6));
    CHECK(p.z() == doctest::Approx(0.5).epsilon(1e-6));  // min z + min(1.5, height / 2)
  }
  CHECK(s[0].y() < -0.8);  // station 0 on the -Y side
}

TEST_CASE("scan: rays hit a cylinder on its surface, on the side facing the station") {
  Mesh m;
  constexpr int kSides = 256;
  add_cylinder(m, 0, 0, 0.1, 0, 1, kSides);
  const Cloud c = lsys::scan::scan(m, one_station());
  REQUIRE(c.size() > 1000);
  REQUIRE(c.origins.size() == 1);
  CHECK(c.stats.rays >= c.size());
  // The facets lie between the inscribed radius r cos(pi / sides) and r.
  const double inner = 0.1 * std::cos(std::numbers::pi / kSides);
  const Eigen::Vector2d toward = c.origins[0].head<2>().normalized();
  std::size_t off_surface = 0, back_side = 0, other_station = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vector3d p = point(c, i);
    const double r = p.head<2>().norm();
    if (r < inner - 1e-5 || r > 0.1 + 1e-5) ++off_surface;
    if (p.head<2>().dot(toward) <= 0) ++back_side;
    if (c.station[i] != 0) ++other_station;
  }
  CHECK(other_station == 0);
  CHECK(off_surface == 0);
  CHECK(back_side == 0);
}

TEST_CASE("scan: a branch hidden behind a box gets no points, and is seen from behind") {
  Mesh m;
  add_box(m, {-0.5, -0.5, 0}, {0.5, 0.5, 1});
  add_cylinder(m, 0, 1, 0.05, 0.2, 0.8, 32);
  auto near_branch = [](const Cloud& c, std::uint32_t station) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < c.size(); ++i) {
      const Vector3d p = point(c, i);
      if (c.station[i] == station && std::hypot(p.x(), p.y() - 1) < 0.1) ++n;
    }
    return n;
  };
  // Station 0 is at y < -2 and z = 0.5: every line from it to the branch crosses the box's
  // front face (y = -0.5) well inside it.
  const Cloud front = lsys::scan::scan(m, one_station());
  REQUIRE(front.origins[0].y() < -2);
  CHECK(front.size() > 1000);  // the box is seen
  CHECK(near_branch(front, 0) == 0);
  // Two stations: station 1 is on the +Y side, in front of the branch.
  ScanOptions o = one_station();
  o.stations = 2;
  const Cloud both = lsys::scan::scan(m, o);
  CHECK(near_branch(both, 0) == 0);
  CHECK(near_branch(both, 1) > 100);
}

TEST_CASE("scan: range noise has the requested spread along the ray") {
  ScanOptions o = one_station();
  o.noise_sigma = 0.002;
  o.seed = 11;
  const Cloud c = lsys::scan::scan(quad(), o);
  REQUIRE(c.size() > 10000);
  const Vector3d s = c.origins[0];
  REQUIRE(s.y() < -1);
  double sum = 0, sum2 = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vector3d v = point(c, i) - s;
    const Vector3d dir = v.normalized();
    const double on_plane = -s.y() / dir.y();  // where the ray meets y = 0
    const double offset = v.norm() - on_plane;
    sum += offset;
    sum2 += offset * offset;
  }
  const double n = static_cast<double>(c.size());
  const double mean = sum / n, sd = std::sqrt(sum2 / n - mean * mean);
  CHECK(std::abs(mean) < 0.0002);
  CHECK(sd == doctest::Approx(0.002).epsilon(0.1));
  // Without noise, the points lie on the plane (float precision at ~4 m).
  const Cloud exact = lsys::scan::scan(quad(), one_station());
  std::size_t off_plane = 0;
  for (std::size_t i = 0; i < exact.size(); ++i)
    if (std::abs(exact.xyz[3 * i + 1]) >= 1e-5) ++off_plane;
  CHECK(off_plane == 0);
}

TEST_CASE("scan: drop-out 0.5 keeps half of the points") {
  const Cloud all = lsys::scan::scan(quad(), one_station());
  ScanOptions o = one_station();
  o.dropout = 0.5;
  o.seed = 3;
  const Cloud kept = lsys::scan::scan(quad(), o);
  REQUIRE(all.size() > 10000);
  const double ratio = static_cast<double>(kept.size()) / static_cast<double>(all.size());
  CHECK(ratio == doctest::Approx(0.5).epsilon(0.06));  // 0.5 +- 0.03
  o.dropout = 1;
  CHECK(lsys::scan::scan(quad(), o).size() == 0);
}

TEST_CASE("scan: mixed pixels lie between an edge and the surface behind it") {
  Mesh m;
  add_cylinder(m, 0, 0, 0.1, 0.5, 1.5, 64);
  // A wall behind the cylinder (seen from station 0 at -Y), filling its silhouette.
  add_quad(m, 1, -1, 1, 0, 2);
  ScanOptions o = one_station();
  auto between = [](const Cloud& cl) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < cl.size(); ++i) {
      const Vector3d p = point(cl, i);
      if (p.y() < 0.9 && std::hypot(p.x(), p.y()) > 0.11) ++n;  // neither wall nor tube
    }
    return n;
  };
  CHECK(between(lsys::scan::scan(m, o)) == 0);
  o.mixed_pixels = true;
  CHECK(between(lsys::scan::scan(m, o)) > 10);
}

TEST_CASE("scan: the same seed gives the same cloud and labels on 1 and 2 threads") {
  Mesh m, leaves;
  add_box(m, {-0.5, -0.5, 0}, {0.5, 0.5, 1});
  add_cylinder(m, 0.8, 0.2, 0.05, 0, 1.2, 16);
  add_quad(leaves, -0.7, -0.3, 0.3, 0.2, 0.8);  // in front of the box, seen from station 0
  ScanOptions o;
  o.angular_step_deg = 0.2;
  o.noise_sigma = 0.01;
  o.dropout = 0.2;
  o.mixed_pixels = true;
  o.seed = 42;
  o.threads = 1;
  const Cloud one = lsys::scan::scan(m, leaves, o);
  o.threads = 2;
  const Cloud two = lsys::scan::scan(m, leaves, o);
  const Cloud again = lsys::scan::scan(m, leaves, o);
  REQUIRE(one.size() > 1000);
  CHECK(one.xyz == two.xyz);
  CHECK(one.station == two.station);
  CHECK(one.leaf == two.leaf);
  CHECK(two.xyz == again.xyz);
  CHECK(two.leaf == again.leaf);
  CHECK(std::count(one.leaf.begin(), one.leaf.end(), 1) > 100);  // the quad is seen
  CHECK(std::count(one.leaf.begin(), one.leaf.end(), 0) > 1000);
  CHECK(one.stats.rays == two.stats.rays);
  o.seed = 43;
  CHECK(lsys::scan::scan(m, leaves, o).xyz != one.xyz);
  for (std::uint32_t s = 0; s < 3; ++s)  // every station sees something
    CHECK(std::count(one.station.begin(), one.station.end(), s) > 100);
}

TEST_CASE("scan: bad options and limits are ScanErrors") {
  ScanOptions o = one_station();
  o.max_points = 10;
  CHECK_THROWS_AS(lsys::scan::scan(quad(), o), lsys::scan::ScanError);
  o = one_station();
  o.angular_step_deg = 0;
  CHECK_THROWS_AS(lsys::scan::scan(quad(), o), lsys::scan::ScanError);
  CHECK_THROWS_AS(lsys::scan::scan(Mesh{}, one_station()), lsys::scan::ScanError);
}

TEST_CASE("scan: the truth skeleton of F F [ + F ] F has one fork") {
  lsys::ir::Program p = lsys::test::compile_ok("axiom: F F [ + F ] F\n");
  const lsys::geom::Geometry g = lsys::grow::grow(p, {}).geometry;
  REQUIRE(g.segments.size() == 4);
  const lsys::core::Skeleton truth = lsys::turtle::skeleton_of(g);
  const auto& nodes = truth.nodes;
  // Four segments, one without a parent: a root plus one end node each. The branch and the
  // third F both start at the end of the second F (node 2), the only node with two children.
  REQUIRE(nodes.size() == 5);
  std::vector<int> children(nodes.size(), 0);
  int roots = 0;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    CHECK(nodes[i].id == static_cast<std::int64_t>(i));
    CHECK(nodes[i].radius == doctest::Approx(0.05));  // the default width 0.1, halved
    if (nodes[i].parent < 0)
      ++roots;
    else
      ++children[static_cast<std::size_t>(nodes[i].parent)];
  }
  CHECK(roots == 1);
  CHECK(std::count_if(children.begin(), children.end(), [](int c) { return c > 1; }) == 1);
  CHECK(children[2] == 2);
  CHECK(nodes[0].position.norm() < 1e-12);
  CHECK((nodes[2].position - Vector3d(0, 0, 2)).norm() < 1e-12);

  const auto dir = lsys::test::fresh_dir("scan-truth");
  const std::string path = (dir / "truth.csv").string();
  lsys::scan::write_truth_csv(truth, path);
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  CHECK(line == "node_id,parent_id,x,y,z,radius");
  std::getline(in, line);
  CHECK(line == "0,,0,0,0,0.05");
  std::getline(in, line);
  CHECK(line == "1,0,0,0,1,0.05");
  // Only the target is left.
  CHECK(std::distance(std::filesystem::directory_iterator(dir),
                      std::filesystem::directory_iterator()) == 1);
}

TEST_CASE("scan: clouds are written as binary PLY and as xyz text, with their leaf labels") {
  Cloud c;
  c.xyz = {1.5f, -2, 3, 0.25f, 0, 1};
  c.station = {0, 2};
  c.leaf = {1, 0};
  const auto dir = lsys::test::fresh_dir("scan-cloud");
  const std::string ply = (dir / "c.ply").string(), xyz = (dir / "c.xyz").string();
  lsys::scan::write_cloud(c, ply);
  lsys::scan::write_cloud(c, xyz);
  std::ifstream in(ply, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  const std::string end = "end_header\n";
  const std::size_t body = text.find(end);
  REQUIRE(body != std::string::npos);
  CHECK(text.find("element vertex 2\n") != std::string::npos);
  CHECK(text.find("format binary_little_endian 1.0\n") != std::string::npos);
  CHECK(text.find("property float z\nproperty uchar station\nproperty uchar leaf\nend_header") !=
        std::string::npos);
  // A point: x y z as 4-byte floats, then its station and its label, one byte each.
  REQUIRE(text.size() - body - end.size() == 2 * 14);
  const char* data = text.data() + body + end.size();
  for (std::size_t i = 0; i < 2; ++i) {
    const char* p = data + 14 * i;
    float x = 0;
    std::memcpy(&x, p, 4);  // the test machines are little-endian
    CHECK(x == c.xyz[3 * i]);
    CHECK(static_cast<unsigned char>(p[12]) == c.station[i]);
    CHECK(static_cast<unsigned char>(p[13]) == c.leaf[i]);
  }
  std::ifstream tin(xyz);
  std::string line;
  std::getline(tin, line);
  CHECK(line == "1.5 -2 3 0 1");
  std::getline(tin, line);
  CHECK(line == "0.25 0 1 2 0");
  Cloud unlabelled = c;
  unlabelled.leaf.pop_back();
  CHECK_THROWS_AS(lsys::scan::write_cloud(unlabelled, xyz), lsys::scan::ScanError);
  CHECK_THROWS_AS(lsys::scan::write_cloud(c, (dir / "c.obj").string()), lsys::scan::ScanError);
  // Both read back through the readers every command uses, which skip the extra property
  // and columns.
  for (const std::string& path : {ply, xyz}) {
    const lsys::core::PointCloud back = lsys::core::read_cloud(path);
    REQUIRE(back.points.size() == 2);
    for (std::size_t i = 0; i < 2; ++i) {
      const Vector3d p = lsys::core::to_file_frame(back, back.points[i].cast<double>());
      CHECK((p - Vector3d(c.xyz[3 * i], c.xyz[3 * i + 1], c.xyz[3 * i + 2])).norm() < 1e-6);
    }
  }
}

TEST_CASE("scan: foliage: the grammar's leaves, none, or synthetic leaves on twigs only") {
  lsys::geom::Geometry g;
  lsys::geom::Segment thick, twig;
  thick.start = {0, 0, 0};
  thick.end = {0, 0, 1};
  thick.radius = 0.05;
  twig.start = {0, 0, 1};
  twig.end = {0, 0, 1.3};
  twig.radius = 0.004;
  twig.parent = 0;
  g.segments = {thick, twig};
  g.polygons.push_back({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}, {0, 1, 0}});
  lsys::scan::FoliageOptions o;
  CHECK(lsys::scan::with_foliage(g, o).polygons.size() == 1);
  o.mode = lsys::scan::Foliage::None;
  CHECK(lsys::scan::with_foliage(g, o).polygons.empty());
  o.mode = lsys::scan::Foliage::Synthetic;
  o.leaves_per_twig = 5;
  o.leaf_size = 0.06;
  lsys::geom::Geometry leafy = lsys::scan::with_foliage(g, o);
  // The grammar's polygon plus 5 leaves on the twig; none on the thick segment.
  REQUIRE(leafy.polygons.size() == 6);
  for (std::size_t i = 1; i < leafy.polygons.size(); ++i) {
    const auto& v = leafy.polygons[i].vertices;
    REQUIRE(v.size() == 4);
    CHECK(v[0].z() >= 1 - 1e-9);  // based on the twig
    CHECK((v[2] - v[0]).norm() == doctest::Approx(0.06));
  }
  CHECK(leafy.segments.size() == 2);  // the skeleton is untouched
  lsys::geom::Geometry again = lsys::scan::with_foliage(g, o);
  CHECK(again.polygons[3].vertices[2] == leafy.polygons[3].vertices[2]);
  o.seed = 1;
  CHECK_FALSE(lsys::scan::with_foliage(g, o).polygons[3].vertices[2] ==
              leafy.polygons[3].vertices[2]);
}
