// Measures of a mesh taken as the truth of the tree it was made from: the volume the mesh
// encloses and the equivalent diameter of its section by a horizontal plane. Both read the
// triangles' winding (counter-clockwise seen from outside, as build() makes them), so they
// are exact for closed, outward-wound parts (tubes and frustums are capped at both ends,
// spheres closed). Parts that overlap (a branch's tube starts inside its parent's) count
// once each: the volume and the area are the sums of the parts', like a cylinder model's.
#pragma once

#include <optional>

#include <Eigen/Core>

#include "lsys/mesh/mesh.hpp"

namespace lsys::mesh {

// The signed volume enclosed by the triangles, the sum of v0 · (v1 × v2) / 6 over them
// (taken about the first vertex, which for a closed mesh changes nothing but the rounding).
// 0 for a mesh without triangles.
double enclosed_volume(const Mesh& m);

// The section of the mesh by the plane z = height_z near a vertical axis through axis_point:
// the triangles' intersection segments with the plane whose both ends lie within
// search_radius of (axis_point.x, axis_point.y), each oriented by its triangle's winding,
// and the signed (shoelace) area A they enclose, taken about the axis point. Returns the
// equivalent diameter 2 sqrt(A / π); none when no segment is kept or A is not positive.
std::optional<double> section_diameter(const Mesh& m, const Eigen::Vector3d& axis_point,
                                       double height_z, double search_radius);

}  // namespace lsys::mesh
