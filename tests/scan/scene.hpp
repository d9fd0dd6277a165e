// Meshes built by hand for the scanner's tests: vertices, triangles, an open vertical tube,
// a box and a quad.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include <Eigen/Core>

#include "lsys/mesh/mesh.hpp"

namespace lsys::test {

inline std::uint32_t add_vertex(mesh::Mesh& m, const Eigen::Vector3d& p) {
  for (int i = 0; i < 3; ++i) {
    m.positions.push_back(static_cast<float>(p[i]));
    m.normals.push_back(0);
    m.colors.push_back(0.5f);
  }
  return static_cast<std::uint32_t>(m.vertex_count() - 1);
}

inline void add_triangle(mesh::Mesh& m, std::uint32_t a, std::uint32_t b, std::uint32_t c) {
  m.indices.insert(m.indices.end(), {a, b, c});
}

// An open vertical tube around (x, y) from z0 to z1.
inline void add_cylinder(mesh::Mesh& m, double x, double y, double radius, double z0, double z1,
                         int sides) {
  const std::uint32_t first = static_cast<std::uint32_t>(m.vertex_count());
  for (int i = 0; i < sides; ++i) {
    const double a = 2 * std::numbers::pi * i / sides;
    add_vertex(m, {x + radius * std::cos(a), y + radius * std::sin(a), z0});
    add_vertex(m, {x + radius * std::cos(a), y + radius * std::sin(a), z1});
  }
  const auto n = static_cast<std::uint32_t>(sides);
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    add_triangle(m, first + 2 * i, first + 2 * j, first + 2 * j + 1);
    add_triangle(m, first + 2 * i, first + 2 * j + 1, first + 2 * i + 1);
  }
}

inline void add_box(mesh::Mesh& m, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  const std::uint32_t f = static_cast<std::uint32_t>(m.vertex_count());
  for (int i = 0; i < 8; ++i)
    add_vertex(m, {i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(), i & 4 ? hi.z() : lo.z()});
  const std::uint32_t q[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                                 {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
  for (const auto& s : q) {
    add_triangle(m, f + s[0], f + s[1], f + s[2]);
    add_triangle(m, f + s[0], f + s[2], f + s[3]);
  }
}

// The quad y = y0, x in [x0, x1], z in [z0, z1], as two triangles.
inline void add_quad(mesh::Mesh& m, double y0, double x0, double x1, double z0, double z1) {
  const std::uint32_t a = add_vertex(m, {x0, y0, z0}), b = add_vertex(m, {x1, y0, z0}),
                      c = add_vertex(m, {x1, y0, z1}), d = add_vertex(m, {x0, y0, z1});
  add_triangle(m, a, b, c);
  add_triangle(m, a, c, d);
}

}  // namespace lsys::test
