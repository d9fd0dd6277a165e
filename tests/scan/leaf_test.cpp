// The scanner's leaf labels: a leaf quad in front of a wood cylinder labels exactly the
// points on the quad; noise and mixed pixels keep each ray's label; either mesh may be empty.
#include <algorithm>
#include <cmath>

#include "lsys/scan/scan.hpp"
#include "scan/scene.hpp"
#include "support.hpp"

namespace {

using Eigen::Vector3d;
using lsys::mesh::Mesh;
using lsys::scan::Cloud;
using lsys::scan::ScanOptions;

// A wood cylinder of radius 0.1 from z = 0 to 1 on the Z axis, and a leaf quad in the plane
// y = kLeafY between it and station 0 (on the -Y side), over its left half and middle third.
constexpr double kLeafY = -0.2;
constexpr double kLeafX0 = -0.15, kLeafX1 = 0, kLeafZ0 = 0.35, kLeafZ1 = 0.65;

Mesh wood() {
  Mesh m;
  lsys::test::add_cylinder(m, 0, 0, 0.1, 0, 1, 64);
  return m;
}

Mesh leaf() {
  Mesh m;
  lsys::test::add_quad(m, kLeafY, kLeafX0, kLeafX1, kLeafZ0, kLeafZ1);
  return m;
}

ScanOptions front_station() {
  ScanOptions o;
  o.stations = 1;
  o.angular_step_deg = 0.1;
  o.threads = 2;
  return o;
}

Vector3d point(const Cloud& c, std::size_t i) {
  return {c.xyz[3 * i], c.xyz[3 * i + 1], c.xyz[3 * i + 2]};
}

std::size_t leaves_in(const Cloud& c) {
  return static_cast<std::size_t>(std::count(c.leaf.begin(), c.leaf.end(), 1));
}

}  // namespace

TEST_CASE("scan: points on the leaf quad are labelled leaf, the others wood") {
  const Cloud c = lsys::scan::scan(wood(), leaf(), front_station());
  REQUIRE(c.leaf.size() == c.size());
  REQUIRE(c.origins[0].y() < -1);
  std::size_t on_quad = 0, on_cylinder = 0, mislabelled = 0, elsewhere = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const Vector3d p = point(c, i);
    // Float coordinates at about 1 m: within 1e-5 of the plane is on it.
    const bool quad = std::abs(p.y() - kLeafY) < 1e-5 && p.x() > kLeafX0 - 1e-5 &&
                      p.x() < kLeafX1 + 1e-5 && p.z() > kLeafZ0 - 1e-5 && p.z() < kLeafZ1 + 1e-5;
    const bool cylinder = std::abs(p.head<2>().norm() - 0.1) < 1e-3;  // 64 facets: 1.2e-4 deep
    if (quad) ++on_quad;
    if (cylinder) ++on_cylinder;
    if (!quad && !cylinder) ++elsewhere;
    if (quad != (c.leaf[i] == 1)) ++mislabelled;
  }
  CHECK(on_quad > 1000);
  CHECK(on_cylinder > 1000);
  CHECK(elsewhere == 0);
  CHECK(mislabelled == 0);
  CHECK(leaves_in(c) == on_quad);
}

TEST_CASE("scan: noise and mixed pixels move points along their rays and keep their labels") {
  // A wall behind the cylinder gives the quad's and the cylinder's edges range jumps.
  Mesh w = wood();
  lsys::test::add_quad(w, 1, -1, 1, 0, 2);
  ScanOptions o = front_station();
  const Cloud exact = lsys::scan::scan(w, leaf(), o);
  o.noise_sigma = 0.01;
  o.mixed_pixels = true;
  o.seed = 5;
  const Cloud moved = lsys::scan::scan(w, leaf(), o);
  // The same rays return (no drop-out), in the same order.
  REQUIRE(moved.size() == exact.size());
  CHECK(moved.xyz != exact.xyz);
  CHECK(moved.leaf == exact.leaf);
  CHECK(leaves_in(exact) > 1000);
}

TEST_CASE("scan: the leaf mesh or the wood mesh may be empty, not both") {
  const ScanOptions o = front_station();
  const Cloud bare = lsys::scan::scan(wood(), Mesh{}, o);
  const Cloud one = lsys::scan::scan(wood(), o);
  REQUIRE(bare.size() > 1000);
  CHECK(bare.xyz == one.xyz);
  CHECK(leaves_in(bare) == 0);
  CHECK(one.leaf == bare.leaf);
  const Cloud leaves_only = lsys::scan::scan(Mesh{}, leaf(), o);
  REQUIRE(leaves_only.size() > 1000);
  CHECK(leaves_in(leaves_only) == leaves_only.size());
  CHECK_THROWS_AS(lsys::scan::scan(Mesh{}, Mesh{}, o), lsys::scan::ScanError);
}
