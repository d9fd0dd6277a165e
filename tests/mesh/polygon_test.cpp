// The mesher's polygons, spheres and limits on geometry built in code: triangulations that
// keep a polygon's area on both sides, closed icospheres, and the triangle limit checked
// before meshing.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

#include "analysis.hpp"
#include "lsys/mesh/mesh.hpp"

namespace {

using lsys::geom::Geometry;
using lsys::geom::Polygon;
using lsys::geom::Sphere;
using lsys::geom::Vec3;
using lsys::mesh::Mesh;
using lsys::mesh::MeshError;
using lsys::mesh::Options;

using namespace lsys::test;  // analysis.hpp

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
                       "--max-triangles)",
                       MeshError);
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
