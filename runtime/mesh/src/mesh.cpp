// The mesher. Needs: a Geometry (any content: invalid parents, zero lengths or radii and
// non-finite values are tolerated). Guarantees: branches (branches.cpp), then polygons
// (polygons.cpp), then spheres (spheres.cpp), in the order of their elements; counts first,
// throws MeshError past Options::max_triangles before allocating the mesh, then allocates
// each array once at its exact size.
//
// Zero: distances at or below eps = 1e-6 times the largest absolute coordinate of the
// geometry (radii included) are zero, about 8 float ulps at that magnitude, so that no
// triangle written in float has zero area: shorter segments are not drawn, rings of a
// smaller chord are one point, polygon vertices closer together are one, thinner
// polygons and ears are dropped, smaller spheres are skipped.
#include "lsys/mesh/mesh.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "branches.hpp"
#include "lsys/core/error.hpp"
#include "lsys/core/limits.hpp"
#include "polygons.hpp"
#include "spheres.hpp"
#include "writer.hpp"

namespace lsys::mesh {

namespace {

constexpr double kRelativeEps = 1e-6;
constexpr int kMaxSubdivisions = 10;  // 20 * 4^10 = 21 M triangles per sphere

double largest_coordinate(const geom::Geometry& g) {
  double s = 0;
  auto add = [&s](double v) {
    if (std::isfinite(v)) s = std::max(s, std::abs(v));
  };
  auto add_point = [&](const geom::Vec3& p) {
    add(p.x());
    add(p.y());
    add(p.z());
  };
  for (const geom::Segment& seg : g.segments) {
    add_point(seg.start);
    add_point(seg.end);
    add(seg.radius);
  }
  for (const geom::Polygon& p : g.polygons) {
    for (const geom::Vec3& v : p.vertices) add_point(v);
  }
  for (const geom::Sphere& sp : g.spheres) {
    add_point(sp.center);
    add(sp.radius);
  }
  return s;
}

}  // namespace

std::uint64_t default_max_triangles() {
  // Half the memory at 64 bytes a triangle: its share of the vertices (position, normal and
  // colour in float) and of the indices, twice over for an exporter's buffers.
  return core::items_in_memory(2, 64);
}

Mesh build(const geom::Geometry& g, const Options& options) {
  if (options.tube_sides < 3) {
    throw MeshError(fmt::format("tube_sides must be at least 3, not {}", options.tube_sides));
  }
  if (options.sphere_subdivisions < 0 || options.sphere_subdivisions > kMaxSubdivisions) {
    throw MeshError(fmt::format("sphere_subdivisions must be from 0 to {}, not {}",
                                kMaxSubdivisions, options.sphere_subdivisions));
  }
  const double eps = kRelativeEps * largest_coordinate(g);

  const detail::BranchPlan branches = detail::plan_branches(g, options, eps);
  const detail::PolygonPlan polygons = detail::plan_polygons(g.polygons, eps);
  detail::Counts n = detail::count_branches(g, branches);
  n += detail::count_polygons(polygons);
  n += detail::count_spheres(g.spheres, options.sphere_subdivisions, eps);
  const std::uint64_t max_triangles =
      options.max_triangles ? options.max_triangles : default_max_triangles();
  if (n.triangles > max_triangles) {
    throw MeshError(fmt::format(
        "the mesh would have {} triangles, over the limit of {} (raise it with --max-triangles)",
        n.triangles, max_triangles));
  }
  if (n.vertices > std::numeric_limits<std::uint32_t>::max()) {
    throw MeshError(fmt::format(
        "the mesh would have {} vertices, more than 32-bit indices can address", n.vertices));
  }

  Mesh m;
  m.positions.resize(3 * n.vertices);
  m.normals.resize(3 * n.vertices);
  m.colors.resize(3 * n.vertices);
  m.indices.resize(3 * n.triangles);
  detail::Writer w(m);
  detail::emit_branches(g, branches, w);
  detail::emit_polygons(polygons, w);
  if (!g.spheres.empty()) {
    detail::emit_spheres(g.spheres, detail::make_icosphere(options.sphere_subdivisions), eps, w);
  }
  if (w.position_cursor() != m.positions.data() + m.positions.size() ||
      w.index_cursor() != m.indices.data() + m.indices.size()) {
    throw core::InternalError("the mesher wrote other sizes than it counted");
  }
  return m;
}

}  // namespace lsys::mesh
