// What the mesher's tests share (mesh_test.cpp, polygon_test.cpp): segments built in code,
// a mesh's vertices, and an analysis of its welded surface (closed, components, signed
// volume, normals).
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <numbers>
#include <numeric>
#include <vector>

#include <doctest/doctest.h>

#include "lsys/mesh/mesh.hpp"

namespace lsys::test {

inline constexpr double kPi = std::numbers::pi;

// A right-handed turtle frame with heading h and left as close to `left` as possible.
inline geom::Frame frame_along(const geom::Vec3& h, const geom::Vec3& left) {
  geom::Frame f;
  f.heading = h.normalized();
  f.left = (left - left.dot(f.heading) * f.heading).normalized();
  f.up = f.heading.cross(f.left);
  return f;
}

inline geom::Segment segment(const geom::Vec3& a, const geom::Vec3& b, double radius,
                             std::int32_t parent = geom::kNone, bool lateral = false,
                             const geom::Vec3& left = geom::Vec3(-1, 0, 0)) {
  geom::Segment s;
  s.start = a;
  s.end = b;
  s.frame_start = s.frame_end = frame_along(b - a, left);
  s.radius = radius;
  s.color = {0.25f, 0.5f, 0.75f};
  s.parent = parent;
  s.lateral = lateral;
  return s;
}

// The area of the regular polygon of n sides inscribed in a circle of radius r.
inline double polygon_area(int n, double r) {
  return 0.5 * n * r * r * std::sin(2 * kPi / n);
}

inline geom::Vec3 position(const mesh::Mesh& m, std::uint32_t v) {
  return {m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]};
}
inline geom::Vec3 normal(const mesh::Mesh& m, std::uint32_t v) {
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
inline Analysis analyze(const mesh::Mesh& m) {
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
    const geom::Vec3 p0 = position(m, i[0]), p1 = position(m, i[1]), p2 = position(m, i[2]);
    const geom::Vec3 face = (p1 - p0).cross(p2 - p0);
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
inline void check_solid(const Analysis& a, std::size_t components) {
  CHECK(a.sizes_consistent);
  CHECK(a.closed);
  CHECK(a.components == components);
  CHECK(a.min_area > 1e-9);
  CHECK(a.max_normal_error < 1e-6);
  CHECK(a.normals_agree);
}

}  // namespace lsys::test
