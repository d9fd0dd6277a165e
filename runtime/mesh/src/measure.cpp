// enclosed_volume() and section_diameter(): the truth a mesh holds about its tree, read from
// the triangles' winding.
//
// Section. A vertex is above the plane when z >= height_z, below otherwise, so that a
// triangle is cut exactly when its vertices are on both sides, along two of its edges. An
// edge's crossing is interpolated from its lower vertex to its upper one, so that the two
// triangles sharing it compute the same point and the cuts close into loops. Walking a
// triangle counter-clockwise (seen from outside), the segment runs from the crossing of the
// edge that goes down to that of the edge that goes up: along ẑ × n, for the outward normal
// n, which keeps the solid on its left seen from above, so that a section's outline runs
// counter-clockwise and its shoelace area is positive.
#include "lsys/mesh/measure.hpp"

#include <cmath>
#include <numbers>

#include <fmt/format.h>

namespace lsys::mesh {

namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

Vector3d vertex(const Mesh& m, std::uint32_t i) {
  if (i >= m.vertex_count())
    throw MeshError(fmt::format("mesh: index {} is past the {} vertices", i, m.vertex_count()));
  const std::size_t k = 3 * static_cast<std::size_t>(i);
  return {m.positions[k], m.positions[k + 1], m.positions[k + 2]};
}

// Where the edge between a vertex below the plane and one above it crosses it.
Vector2d crossing(const Vector3d& below, const Vector3d& above, double z) {
  const double t = (z - below.z()) / (above.z() - below.z());
  return (below + t * (above - below)).head<2>();
}

double cross(const Vector2d& a, const Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

}  // namespace

double enclosed_volume(const Mesh& m) {
  if (m.indices.empty()) return 0;
  const Vector3d origin = vertex(m, m.indices.front());
  double six_volume = 0;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Vector3d a = vertex(m, m.indices[t]) - origin, b = vertex(m, m.indices[t + 1]) - origin,
                   c = vertex(m, m.indices[t + 2]) - origin;
    six_volume += a.dot(b.cross(c));
  }
  return six_volume / 6;
}

std::optional<double> section_diameter(const Mesh& m, const Vector3d& axis_point, double height_z,
                                       double search_radius) {
  const Vector2d centre = axis_point.head<2>();
  double twice_area = 0;
  bool kept = false;
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const Vector3d v[3] = {vertex(m, m.indices[t]), vertex(m, m.indices[t + 1]),
                           vertex(m, m.indices[t + 2])};
    Vector2d down = Vector2d::Zero(), up = Vector2d::Zero();
    bool cut = false;
    for (int e = 0; e < 3; ++e) {
      const Vector3d &a = v[e], &b = v[(e + 1) % 3];
      const bool a_above = a.z() >= height_z, b_above = b.z() >= height_z;
      if (a_above == b_above) continue;
      cut = true;
      if (a_above)
        down = crossing(b, a, height_z);
      else
        up = crossing(a, b, height_z);
    }
    if (!cut) continue;
    const Vector2d p = down - centre, q = up - centre;
    if (p.norm() > search_radius || q.norm() > search_radius) continue;
    kept = true;
    twice_area += cross(p, q);
  }
  if (!kept || !(twice_area > 0)) return std::nullopt;
  return 2 * std::sqrt(twice_area / 2 / std::numbers::pi);
}

}  // namespace lsys::mesh
