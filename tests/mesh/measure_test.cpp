// The mesh's truth measures on meshed segments of known shape: the enclosed volume of tubes
// and frustums, and the equivalent diameter of their horizontal sections. The mesher's rings
// are regular 24-gons inscribed in the segments' circles, written in floats: each measure is
// checked against the polygons as written (to double rounding) where they can be read back,
// and against the ideal 24-gons (to float rounding), derived beside it.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "lsys/mesh/measure.hpp"
#include "lsys/mesh/mesh.hpp"

namespace {

using Eigen::Vector2d;
using lsys::geom::Geometry;
using lsys::geom::Segment;
using lsys::geom::Vec3;
using lsys::mesh::BranchStyle;
using lsys::mesh::Mesh;

constexpr double kPi = std::numbers::pi;
constexpr int kSides = 24;
// Sums of triangles in double over the mesh's own vertices: as exact as double rounding.
constexpr double kExact = 1e-9;

// How far float vertices may move a measure from the ideal polygon's: a coordinate of size
// up to `extent` is rounded by up to 2^-24 extent, which moves a ring's radius r by up to
// sqrt(3) times that, and an area (as r²) twice as much relatively. (The 24-gon prism of
// radius 0.25 at z 3 to 5 comes out 8.6e-8 off, against a tolerance of 4.1e-6.)
double float_tolerance(double extent, double r) {
  return 2 * std::sqrt(3.0) * std::ldexp(extent, -24) / r;
}

// The area of the regular 24-gon inscribed in a circle of radius r: 24 triangles of apex
// angle 15°, 12 r² sin(15°).
double area_24(double r) {
  return 12 * r * r * std::sin(kPi / 12);
}
double equivalent_diameter(double area) {
  return 2 * std::sqrt(area / kPi);
}

Segment segment(const Vec3& a, const Vec3& b, double radius, std::int32_t parent = -1) {
  Segment s;
  s.start = a;
  s.end = b;
  s.frame_start.heading = s.frame_end.heading = (b - a).normalized();
  s.radius = radius;
  s.parent = parent;
  return s;
}

Mesh meshed(const Geometry& g, BranchStyle style = BranchStyle::Tubes) {
  lsys::mesh::Options o;
  o.style = style;
  o.tube_sides = kSides;
  return lsys::mesh::build(g, o);
}

// The area of the mesh's lowest ring as it was written, in floats: its distinct vertices at
// the lowest z, in order of angle about their mean, by the shoelace formula.
double lowest_ring_area(const Mesh& m) {
  float z = m.positions[2];
  for (std::size_t i = 2; i < m.positions.size(); i += 3) z = std::min(z, m.positions[i]);
  std::vector<Vector2d> ring;
  for (std::size_t i = 0; i < m.positions.size(); i += 3) {
    const Vector2d p(m.positions[i], m.positions[i + 1]);
    if (m.positions[i + 2] == z && std::find(ring.begin(), ring.end(), p) == ring.end())
      ring.push_back(p);
  }
  REQUIRE(ring.size() == static_cast<std::size_t>(kSides));
  Vector2d mean = Vector2d::Zero();
  for (const Vector2d& p : ring) mean += p / kSides;
  auto angle = [&](const Vector2d& p) { return std::atan2(p.y() - mean.y(), p.x() - mean.x()); };
  std::sort(ring.begin(), ring.end(),
            [&](const Vector2d& a, const Vector2d& b) { return angle(a) < angle(b); });
  double twice = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vector2d a = ring[i] - mean, b = ring[(i + 1) % ring.size()] - mean;
    twice += a.x() * b.y() - a.y() * b.x();
  }
  return twice / 2;
}

}  // namespace

TEST_CASE("mesh measure: a capped 24-sided tube encloses the 24-gon prism's volume") {
  constexpr double r = 0.25, length = 2;
  Geometry g;
  g.segments.push_back(segment({1, 2, 3}, {1, 2, 3 + length}, r));
  const Mesh m = meshed(g);
  const double v = lsys::mesh::enclosed_volume(m);
  // Closed and wound outwards: exactly the right prism on the ring as written (both rings have
  // the same float x and y, their offsets lying in the horizontal plane).
  CHECK(v == doctest::Approx(lowest_ring_area(m) * length).epsilon(kExact));
  // And the ideal 24-gon prism's 12 r² sin(15°) L, but for the vertices' rounding to floats.
  CHECK(v == doctest::Approx(area_24(r) * length).epsilon(float_tolerance(3 + length, r)));
  CHECK(lsys::mesh::enclosed_volume(Mesh{}) == 0);
}

TEST_CASE("mesh measure: a bent chain is one closed tube: the two prisms' volumes") {
  // The joint ring is the section by the bisecting plane, so each prism is cut obliquely
  // through its axis' end: each keeps the volume area × its axis length.
  constexpr double r = 0.1;
  Geometry g;
  g.segments.push_back(segment({0, 0, 0}, {0, 0, 1}, r));
  g.segments.push_back(segment({0, 0, 1}, {0.6, 0, 1.8}, r, 0));  // length 1
  const double v = lsys::mesh::enclosed_volume(meshed(g));
  CHECK(v == doctest::Approx(area_24(r) * 2).epsilon(float_tolerance(1.8, r)));
}

TEST_CASE("mesh measure: a vertical tube's section is its 24-gon, found near its axis only") {
  constexpr double r = 0.2;
  Geometry g;
  g.segments.push_back(segment({0.5, -1, 0}, {0.5, -1, 3}, r));
  g.segments.push_back(segment({2.5, -1, 0.1}, {2.5, -1, 3}, r));  // another stem, 2 m away
  const Mesh m = meshed(g);
  const auto d = lsys::mesh::section_diameter(m, {0.5, -1, 0}, 1.3, 1.5 * r);
  REQUIRE(d.has_value());
  // A vertical side is cut at its vertices' x and y: the lowest ring as written.
  const double ring = lowest_ring_area(m);
  CHECK(*d == doctest::Approx(equivalent_diameter(ring)).epsilon(kExact));
  CHECK(*d == doctest::Approx(equivalent_diameter(area_24(r))).epsilon(float_tolerance(3, r)));
  // A search radius that takes both stems: their areas add.
  const auto both = lsys::mesh::section_diameter(m, {1.5, -1, 0}, 1.3, 2);
  REQUIRE(both.has_value());
  CHECK(*both ==
        doctest::Approx(equivalent_diameter(2 * area_24(r))).epsilon(float_tolerance(3, r)));
  // Above the tubes, away from them, or in an empty mesh: nothing is cut.
  CHECK_FALSE(lsys::mesh::section_diameter(m, {0.5, -1, 0}, 3.5, 1).has_value());
  CHECK_FALSE(lsys::mesh::section_diameter(m, {-3, -1, 0}, 1.3, 1).has_value());
  CHECK_FALSE(lsys::mesh::section_diameter(Mesh{}, {0, 0, 0}, 1, 1).has_value());
}

TEST_CASE("mesh measure: a frustum's section at a known height, and its volume") {
  // Frustums: the first cone runs from its own radius 0.2 at z = 0 to its continuation's
  // 0.1 at z = 1; the continuation is a prism of radius 0.1 up to z = 2.
  Geometry g;
  g.segments.push_back(segment({0, 0, 0}, {0, 0, 1}, 0.2));
  g.segments.push_back(segment({0, 0, 1}, {0, 0, 2}, 0.1, 0));
  const Mesh m = meshed(g, BranchStyle::Frustums);
  const double tolerance = float_tolerance(2, 0.1);
  // At z = 0.25 the section is the 24-gon of circumradius 0.2 - 0.1 × 0.25 = 0.175.
  const auto d = lsys::mesh::section_diameter(m, {0, 0, 0}, 0.25, 0.3);
  REQUIRE(d.has_value());
  CHECK(*d == doctest::Approx(equivalent_diameter(area_24(0.175))).epsilon(tolerance));
  // Similar 24-gons: the frustum h / 3 (A0 + A1 + sqrt(A0 A1)), then the prism A1 × 1.
  const double a0 = area_24(0.2), a1 = area_24(0.1);
  const double expected = (a0 + a1 + std::sqrt(a0 * a1)) / 3 + a1;
  CHECK(lsys::mesh::enclosed_volume(m) == doctest::Approx(expected).epsilon(tolerance));
}
