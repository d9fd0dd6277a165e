// Triangle meshes: flat arrays that go straight into GL buffers and into the exporters.
#pragma once

#include "lsys/core/error.hpp"

#include <cstdint>
#include <stdexcept>
#include <vector>

#include "lsys/turtle/geometry.hpp"

namespace lsys::mesh {

struct Mesh {
  std::vector<float> positions;        // x y z per vertex
  std::vector<float> normals;          // unit normal per vertex
  std::vector<float> colors;           // r g b per vertex, in [0, 1]
  std::vector<std::uint32_t> indices;  // three per triangle, counter-clockwise seen from outside

  std::size_t vertex_count() const { return positions.size() / 3; }
  std::size_t triangle_count() const { return indices.size() / 3; }
};

enum class BranchStyle {
  Tubes,     // generalized cylinders: one smooth tube along each unbranched chain
  Frustums,  // one truncated cone per segment, as the paper's "round platforms"
};

struct Options {
  BranchStyle style = BranchStyle::Tubes;
  int tube_sides = 8;               // vertices around a branch, >= 3
  int sphere_subdivisions = 2;      // icosphere subdivisions of '@O' spheres
  std::uint64_t max_triangles = 0;  // an error past it; 0: default_max_triangles()
};

// What fits in about half of this machine's memory, with room for an exporter's copy.
std::uint64_t default_max_triangles();

// Meshes every segment, polygon and sphere. Throws MeshError past options.max_triangles.
Mesh build(const geom::Geometry& g, const Options& options = {});

struct MeshError : core::InputError {
  using core::InputError::InputError;
};

}  // namespace lsys::mesh
