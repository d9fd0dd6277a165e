// The mesher on geometry built in code: closed, consistently wound surfaces of the expected
// sizes and volumes. Expected counts and volumes are derived in the comments beside them.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "analysis.hpp"
#include "lsys/mesh/mesh.hpp"

namespace {

using lsys::geom::Geometry;
using lsys::geom::kNone;
using lsys::geom::Segment;
using lsys::geom::Vec3;
using lsys::mesh::BranchStyle;
using lsys::mesh::Mesh;
using lsys::mesh::Options;

using namespace lsys::test;  // analysis.hpp

Options with(BranchStyle style, int sides) {
  Options o;
  o.style = style;
  o.tube_sides = sides;
  return o;
}

// Rotation by `angle` about the unit axis.
Vec3 rotated(const Vec3& v, const Vec3& axis, double angle) {
  return Eigen::AngleAxisd(angle, axis.normalized()) * v;
}

}  // namespace

TEST_CASE("mesh: one straight segment is a closed prism of the exact volume") {
  for (int sides : {3, 5, 8, 16}) {
    CAPTURE(sides);
    Geometry g;
    g.segments.push_back(segment({1, 2, 3}, {1, 2, 5}, 0.25));
    for (BranchStyle style : {BranchStyle::Tubes, BranchStyle::Frustums}) {
      const Mesh m = lsys::mesh::build(g, with(style, sides));
      // Two rings of `sides` vertices, joined by two triangles per side: 2 sides; each
      // end a flat fan from the ring's first vertex: sides - 2 triangles, on its own copy
      // of the ring (flat normals). 4 sides - 4 triangles, 4 sides vertices.
      CHECK(m.triangle_count() == static_cast<std::size_t>(4 * sides - 4));
      CHECK(m.vertex_count() == static_cast<std::size_t>(4 * sides));
      const Analysis a = analyze(m);
      check_solid(a, 1);
      // The polygon approximation of the cylinder: a prism on the inscribed polygon.
      CHECK(a.volume == doctest::Approx(polygon_area(sides, 0.25) * 2).epsilon(1e-6));
    }
  }
}

TEST_CASE("mesh: tube side vertices have radial normals, caps flat ones, colours per vertex") {
  Geometry g;
  g.segments.push_back(segment({0, 0, 0}, {0, 0, 1}, 0.5));
  const Mesh m = lsys::mesh::build(g, with(BranchStyle::Tubes, 6));
  for (std::uint32_t v = 0; v < m.vertex_count(); ++v) {
    const Vec3 p = position(m, v), n = normal(m, v);
    const bool radial = std::abs(n.z()) < 1e-6 && (n - Vec3(p.x(), p.y(), 0) / 0.5).norm() < 1e-6;
    const bool flat = (n - Vec3(0, 0, p.z() > 0.5 ? 1 : -1)).norm() < 1e-6;
    CHECK((radial || flat));
    CHECK(m.colors[3 * v] == 0.25f);
    CHECK(m.colors[3 * v + 1] == 0.5f);
    CHECK(m.colors[3 * v + 2] == 0.75f);
  }
}

TEST_CASE("mesh: a chain of two segments is one closed tube, mitred at the joint") {
  // Segment b turns by `turn` from segment a, in the plane of a's heading and left; both
  // have length 1 and radius 0.2. The joint ring is the section of both prisms by the
  // bisecting plane, so each prism is cut obliquely through its axis' end point: an
  // oblique cut through the centroid keeps the volume, and the tube is exactly the two
  // prisms: volume = polygon area x (1 + 1).
  for (double degrees : {30.0, 90.0, 115.0}) {
    CAPTURE(degrees);
    const double turn = degrees * kPi / 180;
    const int sides = 8;
    Geometry g;
    g.segments.push_back(segment({0, 0, 0}, {0, 0, 1}, 0.2));
    const Vec3 dir = rotated({0, 0, 1}, {0, 1, 0}, -turn);  // towards -x: the left
    g.segments.push_back(segment({0, 0, 1}, Vec3(0, 0, 1) + dir, 0.2, 0));
    const Mesh m = lsys::mesh::build(g, with(BranchStyle::Tubes, sides));
    // Three rings, two bands of 2 sides, two fans of sides - 2: 6 sides - 4 triangles; the
    // joint ring is shared by both bands: 3 rings + 2 caps = 5 sides vertices.
    CHECK(m.triangle_count() == static_cast<std::size_t>(6 * sides - 4));
    CHECK(m.vertex_count() == static_cast<std::size_t>(5 * sides));
    const Analysis a = analyze(m);
    check_solid(a, 1);
    CHECK(a.volume == doctest::Approx(polygon_area(sides, 0.2) * 2).epsilon(1e-5));
  }
}

TEST_CASE("mesh: a chain out of the plane keeps its rings untwisted and closed") {
  // Turns about changing axes: the tube stays closed, and while no joint turns by more than
  // 120 degrees (the miter stretch stays below its clamp of 2) each joint ring lies on the
  // straight edges of both prisms, so the volume is still the polygon area x length.
  Geometry g;
  Vec3 p(0, 0, 0), h(0, 0, 1);
  const Vec3 axes[] = {{0, 1, 0}, {1, 0, 0}, {1, 1, 0}, {0.3, -1, 0.2}, {1, 0, 1}};
  for (int i = 0; i < 6; ++i) {
    const Vec3 q = p + 0.5 * h;
    g.segments.push_back(segment(p, q, 0.1, i == 0 ? kNone : i - 1));
    p = q;
    if (i < 5) h = rotated(h, axes[i], 0.6);
  }
  const Mesh m = lsys::mesh::build(g, with(BranchStyle::Tubes, 7));
  CHECK(m.triangle_count() == static_cast<std::size_t>(6 * 2 * 7 + 2 * 5));
  const Analysis a = analyze(m);
  check_solid(a, 1);
  CHECK(a.volume == doctest::Approx(polygon_area(7, 0.1) * 3).epsilon(1e-5));
}

TEST_CASE("mesh: sharp and reversing chains stay closed with no degenerate triangle") {
  for (double degrees : {150.0, 179.0, 180.0}) {
    CAPTURE(degrees);
    const double turn = degrees * kPi / 180;
    Geometry g;
    g.segments.push_back(segment({0, 0, 0}, {0, 0, 1}, 0.1));
    const Vec3 dir = rotated({0, 0, 1}, {0, 1, 0}, -turn);
    g.segments.push_back(segment({0, 0, 1}, Vec3(0, 0, 1) + dir, 0.1, 0));
    const Mesh m = lsys::mesh::build(g, with(BranchStyle::Tubes, 8));
    CHECK(m.triangle_count() == 6 * 8 - 4);
    const Analysis a = analyze(m);
    CHECK(a.closed);
    CHECK(a.min_area > 1e-9);
    CHECK(a.max_normal_error < 1e-6);
  }
}

TEST_CASE("mesh: a parent and a lateral child are two closed tubes") {
  // The child turns 45 degrees about an axis that is no ring vertex's direction, so the two
  // tubes share no vertex position where they overlap.
  const int sides = 8;
  const Vec3 axis(std::cos(0.3), std::sin(0.3), 0);
  const Vec3 dir = rotated({0, 0, 1}, axis, kPi / 4);
  const Vec3 left = rotated({-1, 0, 0}, axis, kPi / 4);
  for (bool with_continuation : {false, true}) {
    CAPTURE(with_continuation);
    Geometry g;
    g.segments.push_back(segment({0, 0, 0}, {0, 0, 1}, 0.1));
    g.segments.push_back(segment({0, 0, 1}, Vec3(0, 0, 1) + 0.5 * dir, 0.05, 0, true, left));
    if (with_continuation) g.segments.push_back(segment({0, 0, 1}, {0, 0, 2}, 0.08, 0));
    const Mesh m = lsys::mesh::build(g, with(BranchStyle::Tubes, sides));
    // The lateral tube: one segment, 4 sides - 4 triangles. The parent's tube: the same, or
    // with its continuation a chain of two: 6 sides - 4.
    const std::size_t parent = with_continuation ? 6 * sides - 4 : 4 * sides - 4;
    CHECK(m.triangle_count() == parent + 4 * sides - 4);
    const Analysis a = analyze(m);
    check_solid(a, 2);
    // Closed surfaces add their volumes. Lateral: a prism of length 0.5. Parent alone: a
    // prism of length 1. Parent and continuation (straight): rings of radius 0.1, the mean
    // 0.09 at the joint and 0.08: two frustums of height 1 (exact pyramid frustums, the
    // rings being aligned): h/3 (A0 + A1 + sqrt(A0 A1)).
    auto frustum = [&](double r0, double r1) {
      const double a0 = polygon_area(sides, r0), a1 = polygon_area(sides, r1);
      return (a0 + a1 + std::sqrt(a0 * a1)) / 3;
    };
    const double lateral = polygon_area(sides, 0.05) * 0.5;
    const double expected = lateral + (with_continuation ? frustum(0.1, 0.09) + frustum(0.09, 0.08)
                                                         : polygon_area(sides, 0.1));
    CHECK(a.volume == doctest::Approx(expected).epsilon(1e-5));
  }
}

TEST_CASE("mesh: chains skip zero-length segments and split rings where the colour changes") {
  const int sides = 6;
  Geometry g;
  g.segments.push_back(segment({0, 0, 0}, {0, 0, 1}, 0.1));
  Segment zero = segment({0, 0, 1}, {0, 0, 2}, 0.1, 0);
  zero.end = zero.start;
  g.segments.push_back(zero);
  g.segments.push_back(segment({0, 0, 1}, {0, 0, 2}, 0.1, 1));
  g.segments.back().color = {1, 0, 0};
  const Mesh m = lsys::mesh::build(g, with(BranchStyle::Tubes, sides));
  // Two drawn segments: 6 sides - 4 triangles; the joint ring twice (two colours): 4 rings
  // and 2 caps, 6 sides vertices.
  CHECK(m.triangle_count() == static_cast<std::size_t>(6 * sides - 4));
  CHECK(m.vertex_count() == static_cast<std::size_t>(6 * sides));
  const Analysis a = analyze(m);
  check_solid(a, 1);
  CHECK(a.volume == doctest::Approx(polygon_area(sides, 0.1) * 2).epsilon(1e-6));
  // Each triangle has the colour of its segment: red ones above z = 1, the others below.
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    double z = 0;
    for (int k = 0; k < 3; ++k) z += position(m, m.indices[3 * t + k]).z() / 3;
    for (int k = 0; k < 3; ++k) {
      CHECK(m.colors[3 * m.indices[3 * t + k]] == (z > 1 ? 1.0f : 0.25f));
    }
  }
}

TEST_CASE("mesh: zero radii make cones and nothing else degenerate") {
  Geometry g;
  g.segments.push_back(segment({0, 0, 0}, {0, 0, 1}, 0.1));
  g.segments.push_back(segment({0, 0, 1}, {0, 0, 2}, 0.0, 0));
  g.segments.push_back(segment({0, 0, 2}, {0, 0, 3}, 0.0, 1));
  g.segments.push_back(segment({0, 0, 3}, {0, 0, 4}, 0.1, 2));
  g.segments.push_back(segment({5, 0, 0}, {5, 0, 1}, 0.0));  // alone: nothing
  for (BranchStyle style : {BranchStyle::Tubes, BranchStyle::Frustums}) {
    const Mesh m = lsys::mesh::build(g, with(style, 8));
    const Analysis a = analyze(m);
    // As frustums, the prism of segment 3 starts where the cone of segment 2 ends, with the
    // same ring: their caps coincide, and the welded edges there have four triangles.
    if (style == BranchStyle::Tubes) CHECK(a.closed);
    CHECK(a.min_area > 1e-9);
    CHECK(a.normals_agree);
    // Bands: two full rings 2 x 8 triangles, a full ring and an apex 8, two apexes none.
    // Tubes: ring radii 0.1, 0.05 (the mean), 0, 0.05, 0.1: bands 16 + 8 + 8 + 16 and two
    // caps of 6: 60. Frustums: segment 0 a cone from 0.1 to its child's 0 (8, one cap 6),
    // segment 1 from 0 to 0 nothing, segment 2 a cone from 0 to 0.1 (8 + 6), segment 3 a
    // prism (16 + 2 x 6): 56.
    CHECK(m.triangle_count() == (style == BranchStyle::Tubes ? 60u : 56u));
    // No unused vertex.
    std::vector<bool> used(m.vertex_count(), false);
    for (std::uint32_t i : m.indices) used[i] = true;
    CHECK(std::count(used.begin(), used.end(), false) == 0);
  }
}

TEST_CASE("mesh: frustums are closed truncated cones of the exact volume") {
  // A parent of radius 0.2 and length 1 continued by a child of radius 0.1 and length 0.5,
  // bent about a generic axis (their end and start caps share no position). The parent
  // goes from 0.2 to the child's 0.1 with aligned rings: a pyramid frustum,
  // h/3 (A0 + A1 + sqrt(A0 A1)); the child has no continuation: a prism.
  const int sides = 8;
  const Vec3 axis(std::cos(0.3), std::sin(0.3), 0);
  const Vec3 dir = rotated({0, 0, 1}, axis, 0.5);
  Geometry g;
  g.segments.push_back(segment({0, 0, 0}, {0, 0, 1}, 0.2));
  g.segments.push_back(
      segment({0, 0, 1}, Vec3(0, 0, 1) + 0.5 * dir, 0.1, 0, false, rotated({-1, 0, 0}, axis, 0.5)));
  const Mesh m = lsys::mesh::build(g, with(BranchStyle::Frustums, sides));
  CHECK(m.triangle_count() == static_cast<std::size_t>(2 * (4 * sides - 4)));
  const Analysis a = analyze(m);
  check_solid(a, 2);
  const double a0 = polygon_area(sides, 0.2), a1 = polygon_area(sides, 0.1);
  const double expected = (a0 + a1 + std::sqrt(a0 * a1)) / 3 + a1 * 0.5;
  CHECK(a.volume == doctest::Approx(expected).epsilon(1e-5));

  // The cone to a point: a child of radius 0 ends the parent in an apex (sides triangles,
  // one cap): volume h/3 A0; the child itself (0 to 0) is not drawn.
  g.segments[1].radius = 0;
  const Mesh cone = lsys::mesh::build(g, with(BranchStyle::Frustums, sides));
  CHECK(cone.triangle_count() == static_cast<std::size_t>(sides + sides - 2));
  const Analysis c = analyze(cone);
  check_solid(c, 1);
  CHECK(c.volume == doctest::Approx(a0 / 3).epsilon(1e-5));
}
