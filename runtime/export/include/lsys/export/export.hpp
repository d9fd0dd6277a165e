// Mesh files: OBJ (+MTL), binary PLY, binary STL, glTF 2.0 (.glb and .gltf). Every writer
// writes to a temporary file beside the target and renames it, so a failed export leaves
// no partial file. The readers read back what the writers write (for tests and tools).
#pragma once

#include <optional>
#include <string>

#include "lsys/core/error.hpp"
#include "lsys/mesh/mesh.hpp"

namespace lsys::exporter {

enum class Format { Obj, Ply, Stl, Glb, Gltf };

// The format named by a path's extension (.obj .ply .stl .glb .gltf, any case).
std::optional<Format> format_of(const std::string& path);

// Throws ExportError when the mesh cannot be written (a non-finite number, an index out of
// range), core::IoError when the file cannot.
void write(const mesh::Mesh& m, const std::string& path, Format format);

// Reads a mesh written by `write` (positions, indices, and normals and colours where the
// format has them). Throws ExportError on a malformed file, core::IoError (core::ReadError)
// when it cannot be read.
mesh::Mesh read(const std::string& path, Format format);

// A mesh that cannot be written, or a file that is not a mesh of its format: bad input.
struct ExportError : core::InputError {
  using core::InputError::InputError;
};

}  // namespace lsys::exporter
