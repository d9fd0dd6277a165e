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

#include "lsys/mesh/mesh.hpp"

namespace {

using lsys::geom::Color;
using lsys::geom::Frame;
using lsys::geom::Geometry;
using lsys::geom::kNone;
using lsys::geom::Polygon;
using lsys::geom::Segment;
using lsys::geom::Sphere;
using lsys::geom::Vec3;
using lsys::mesh::BranchStyle;
using lsys::mesh::Mesh;
using lsys::mesh::MeshError;
using lsys::mesh::Options;

constexpr double kPi = std::numbers::pi;

// A right-handed turtle frame with heading h and left as close to `left` as possible.
Frame frame_along(const Vec3& h, const Vec3& left) {
  Frame f;
  f.heading = h.normalized();
  f.left = (left - left.dot(f.heading) * f.heading).normalized();
  f.up = f.heading.cross(f.left);
  return f;
}

Segment segment(const Vec3& a, const Vec3& b, double radius, std::int32_t parent = kNone,
                bool lateral = false, const Vec3& left = Vec3(-1, 0, 0)) {
  Segment s;
  s.start = a;
  s.end = b;
  s.frame_start = s.frame_end = frame_along(b - a, left);
  s.radius = radius;
  s.color = {0.25f, 0.5f, 0.75f};
  s.parent = parent;
  s.lateral = lateral;
  return s;
}

Options with(BranchStyle style, int sides) {
  Options o;
  o.style = style;
  o.tube_sides = sides;
  return o;
}

// The area of the regular polygon of n sides inscribed in a circle of radius r.
double polygon_area(int n, double r) {
  return 0.5 * n * r * r * std::sin(2 * kPi / n);
}

Vec3 position(const Mesh& m, std::uint32_t v) {
  return {m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]};
}
Vec3 normal(const Mesh& m, std::uint32_t v) {
  return {m.normals[3 * v], m.normals[3 * v + 1], m.normals[3 * v + 2]};
}

struct Analysis {
  bool closed = true;          // every directed edge once, and its reverse once (welded)
  std::size_t components = 0;  // connected pieces of the welded surface
  double volume = 0;           // signed, by the divergence theorem
  double min_area = 1e300;
  double max_normal_error = 0;  // | |n| - 1 | over the vertices
  bool normals_agree = true;    // each face normal (from the winding) along its vertex normals
  bool sizes_consistent = true;
};

// Vertices at the same float position are one (caps have their own vertices, with flat
// normals, at the positions of the tube's end rings).
Analysis analyze(const Mesh& m) {
  Analysis a;
  const std::size_t nv = m.vertex_count();
  a.sizes_consistent = m.positions.size() == 3 * nv && m.normals.size() == 3 * nv &&
                       m.colors.size() == 3 * nv && m.indices.size() % 3 == 0;
  std::map<std::array<float, 3>, std::uint32_t> ids;
  std::vector<std::uint32_t> weld(nv);
  for (std::uint32_t v = 0; v < nv; ++v) {
    std::array<float, 3> p{m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]};
    weld[v] = ids.try_emplace(p, static_cast<std::uint32_t>(ids.size())).first->second;
    a.max_normal_error = std::max(a.max_normal_error, std::abs(normal(m, v).norm() - 1));
  }
  std::vector<std::uint32_t> root(ids.size());
  std::iota(root.begin(), root.end(), 0u);
  auto find = [&](std::uint32_t x) {
    while (root[x] != x) x = root[x] = root[root[x]];
    return x;
  };
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> edges;
  std::vector<bool> used(ids.size(), false);
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const std::uint32_t* i = &m.indices[3 * t];
    const Vec3 p0 = position(m, i[0]), p1 = position(m, i[1]), p2 = position(m, i[2]);
    const Vec3 face = (p1 - p0).cross(p2 - p0);
    a.min_area = std::min(a.min_area, face.norm() / 2);
    a.volume += p0.dot(p1.cross(p2)) / 6;
    if (face.dot(normal(m, i[0]) + normal(m, i[1]) + normal(m, i[2])) <= 0) {
      a.normals_agree = false;
    }
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t u = weld[i[k]], w = weld[i[(k + 1) % 3]];
      ++edges[{u, w}];
      used[u] = used[w] = true;
      root[find(u)] = find(w);
    }
  }
  for (const auto& [e, count] : edges) {
    auto back = edges.find({e.second, e.first});
    if (count != 1 || back == edges.end() || back->second != 1) a.closed = false;
  }
  for (std::uint32_t x = 0; x < root.size(); ++x) {
    if (used[x] && find(x) == x) ++a.components;
  }
  return a;
}

// The properties every mesh of a closed solid has.
void check_solid(const Analysis& a, std::size_t components) {
  CHECK(a.sizes_consistent);
  CHECK(a.closed);
  CHECK(a.components == components);
  CHECK(a.min_area > 1e-9);
  CHECK(a.max_normal_error < 1e-6);
  CHECK(a.normals_agree);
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

namespace {

struct Faces {
  double front_area = 0, back_area = 0;  // signed along the polygon's normal n
  std::size_t front = 0, back = 0;
  bool all_oriented = true;  // each triangle wound around its vertex normals, non-degenerate
  std::vector<Vec3> front_centroids;
};

Faces faces(const Mesh& m, const Vec3& n) {
  Faces f;
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    const std::uint32_t* i = &m.indices[3 * t];
    const Vec3 p0 = position(m, i[0]), p1 = position(m, i[1]), p2 = position(m, i[2]);
    const Vec3 cross = (p1 - p0).cross(p2 - p0);
    const double signed_area = cross.dot(n) / 2;
    if (!(cross.dot(normal(m, i[0])) > 1e-12)) f.all_oriented = false;
    if (normal(m, i[0]).dot(n) > 0) {
      f.front_area += signed_area;
      ++f.front;
      f.front_centroids.push_back((p0 + p1 + p2) / 3);
    } else {
      f.back_area += signed_area;
      ++f.back;
    }
  }
  return f;
}

}  // namespace

TEST_CASE("mesh: a convex pentagon is 3 triangles on each side") {
  Geometry g;
  Polygon p;
  for (int k = 0; k < 5; ++k) {
    const double phi = 2 * kPi * k / 5;
    p.vertices.push_back(Vec3(2 * std::cos(phi), 0, 2 * std::sin(phi)) + Vec3(1, 1, 1));
  }
  g.polygons.push_back(p);
  const Mesh m = lsys::mesh::build(g);
  // n - 2 = 3 ears per side, both sides.
  CHECK(m.triangle_count() == 6);
  CHECK(m.vertex_count() == 10);
  // The vertices go from +x towards +z: counter-clockwise around -y.
  const Faces f = faces(m, {0, -1, 0});
  CHECK(f.front == 3);
  CHECK(f.back == 3);
  CHECK(f.all_oriented);
  CHECK(f.front_area == doctest::Approx(polygon_area(5, 2)).epsilon(1e-6));
  CHECK(f.back_area == doctest::Approx(-polygon_area(5, 2)).epsilon(1e-6));
  const Analysis a = analyze(m);
  CHECK(a.max_normal_error < 1e-6);
  CHECK(a.min_area > 1e-6);
}

TEST_CASE("mesh: a concave L-shape keeps its area, clockwise or not") {
  // The L: the square [0,2]^2 without [1,2]^2, area 3; 6 vertices, 4 ears per side.
  const std::vector<Vec3> l = {{0, 0, 0}, {2, 0, 0}, {2, 1, 0}, {1, 1, 0}, {1, 2, 0}, {0, 2, 0}};
  for (bool reversed : {false, true}) {
    CAPTURE(reversed);
    Geometry g;
    Polygon p;
    p.vertices = l;
    if (reversed) std::reverse(p.vertices.begin(), p.vertices.end());
    g.polygons.push_back(p);
    const Mesh m = lsys::mesh::build(g);
    CHECK(m.triangle_count() == 8);
    const Vec3 n(0, 0, reversed ? -1 : 1);
    const Faces f = faces(m, n);
    CHECK(f.front == 4);
    CHECK(f.all_oriented);
    CHECK(f.front_area == doctest::Approx(3).epsilon(1e-9));
    CHECK(f.back_area == doctest::Approx(-3).epsilon(1e-9));
    // Every triangle inside the L (not over the missing square).
    for (const Vec3& c : f.front_centroids) CHECK(!(c.x() > 1 && c.y() > 1));
  }
}

TEST_CASE("mesh: polygons drop repeated and collinear vertices and degenerate polygons") {
  Geometry g;
  Polygon square;  // the unit square with each side's midpoint, a repeated corner and the
                   // first vertex repeated at the end
  square.vertices = {{0, 0, 0}, {0.5, 0, 0}, {1, 0, 0}, {1, 0, 0},   {1, 0.5, 0},
                     {1, 1, 0}, {0.5, 1, 0}, {0, 1, 0}, {0, 0.5, 0}, {0, 0, 0}};
  g.polygons.push_back(square);
  Polygon two;
  two.vertices = {{0, 0, 0}, {1, 0, 0}, {0, 0, 0}, {1, 0, 0}};
  g.polygons.push_back(two);
  Polygon line;
  line.vertices = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {3, 3, 3}};
  g.polygons.push_back(line);
  g.polygons.push_back(Polygon{});
  const Mesh m = lsys::mesh::build(g);
  const Faces f = faces(m, {0, 0, 1});
  CHECK(f.all_oriented);
  CHECK(f.front_area == doctest::Approx(1).epsilon(1e-9));
  CHECK(f.back_area == doctest::Approx(-1).epsilon(1e-9));
  const Analysis a = analyze(m);
  CHECK(a.min_area > 1e-6);
  // At most n - 2 = 6 triangles a side over the 8 distinct vertices, at least the square's 2.
  CHECK(f.front >= 2);
  CHECK(f.front <= 6);
}

TEST_CASE("mesh: an icosphere is closed and close to the sphere's volume") {
  for (int s : {0, 1, 2, 3}) {
    CAPTURE(s);
    Geometry g;
    g.spheres.push_back(Sphere{{1, -2, 3}, 0.5, {1, 1, 0}});
    Options o;
    o.sphere_subdivisions = s;
    const Mesh m = lsys::mesh::build(g, o);
    // 20 faces split in four s times; 10 4^s + 2 vertices (Euler: V - E + F = 2).
    const std::size_t four_s = std::size_t{1} << (2 * s);
    CHECK(m.triangle_count() == 20 * four_s);
    CHECK(m.vertex_count() == 10 * four_s + 2);
    const Analysis a = analyze(m);
    check_solid(a, 1);
    // The inscribed polyhedron is smaller than the sphere: by 3.4 % at s = 2 and 0.9 % at
    // s = 3 (computed from the construction), 13 % at s = 1.
    const double ratio = a.volume / (4.0 / 3 * kPi * 0.125);
    CHECK(ratio < 1);
    if (s >= 2) CHECK(ratio > 0.96);
    if (s >= 3) CHECK(ratio > 0.99);
    for (std::uint32_t v = 0; v < m.vertex_count(); ++v) {
      const Vec3 d = position(m, v) - Vec3(1, -2, 3);
      CHECK(d.norm() == doctest::Approx(0.5).epsilon(1e-6));
      CHECK((normal(m, v) - d / 0.5).norm() < 1e-5);
    }
  }
}

TEST_CASE("mesh: max_triangles is checked before meshing") {
  Geometry g;
  g.segments.push_back(segment({0, 0, 0}, {0, 0, 1}, 0.1));
  g.spheres.push_back(Sphere{{0, 0, 0}, 1, {}});
  Options o;  // 8 sides: 28 triangles; subdivisions 2: 320
  o.max_triangles = 347;
  CHECK_THROWS_WITH_AS(lsys::mesh::build(g, o),
                       "the mesh would have 348 triangles, over the limit of 347 (raise it with "
                       "--max-triangles)", MeshError);
  o.max_triangles = 348;
  CHECK(lsys::mesh::build(g, o).triangle_count() == 348);
  o.tube_sides = 2;
  CHECK_THROWS_AS(lsys::mesh::build(g, o), MeshError);
}

TEST_CASE("mesh: an empty geometry is an empty mesh") {
  const Mesh m = lsys::mesh::build(Geometry{});
  CHECK(m.vertex_count() == 0);
  CHECK(m.triangle_count() == 0);
}
