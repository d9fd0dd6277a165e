// Wavefront OBJ with its MTL material library.
//
// OBJ has no standard vertex colours, so colours travel as materials: one material per
// distinct 8-bit colour, named lsys_RRGGBB, with that colour as Kd. A triangle takes the
// colour of its first vertex; triangles keep their order and `usemtl` is written where the
// colour changes. Faces are `f a//a b//b c//c` (1-based, vertex and normal share numbers).
// The first line states the counts and the last line closes the file, so that the reader
// can tell a truncated file of ours from a short one.
//
// The reader takes v (x y z, optionally r g b), vn, f (v, v/t, v//n, v/t/n, negative
// indices, polygons fan-triangulated), mtllib and usemtl, and ignores the rest. A vertex
// used with two different normals becomes two vertices. A vertex's colour is its own
// `v` colour, else the material of a triangle it starts, else that of any triangle using
// it, else white; so every colour is read back when each triangle has one colour or when
// every vertex starts some triangle.
#pragma once

#include <string_view>

namespace lsys::exporter::detail::obj {

inline constexpr std::string_view kObjHeader = "# lsys mesh: ";
inline constexpr std::string_view kObjEnd = "# end of lsys mesh";
inline constexpr std::string_view kMtlHeader = "# lsys materials: ";
inline constexpr std::string_view kMtlEnd = "# end of lsys materials";

}  // namespace lsys::exporter::detail::obj
