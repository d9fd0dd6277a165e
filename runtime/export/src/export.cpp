// The exporters' entry points: format by extension, and dispatch to the format files
// (obj.cpp, ply.cpp, stl.cpp, gltf.cpp). What is wrong with a mesh or a file's content becomes
// an ExportError naming the file; a file that cannot be written or read is core's IoError.
#include "lsys/export/export.hpp"

#include <algorithm>
#include <cctype>
#include <filesystem>

#include <fmt/format.h>

#include "common.hpp"
#include "formats.hpp"

namespace lsys::exporter {

std::optional<Format> format_of(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".obj") return Format::Obj;
  if (ext == ".ply") return Format::Ply;
  if (ext == ".stl") return Format::Stl;
  if (ext == ".glb") return Format::Glb;
  if (ext == ".gltf") return Format::Gltf;
  return std::nullopt;
}

void write(const mesh::Mesh& m, const std::string& path, Format format) {
  try {
    mesh::Mesh p = detail::prepared(m);
    std::vector<detail::OutputFile> files;
    switch (format) {
      case Format::Obj: files = detail::encode_obj(p, path); break;
      case Format::Ply: files.push_back({path, detail::encode_ply(p)}); break;
      case Format::Stl: files.push_back({path, detail::encode_stl(p)}); break;
      case Format::Glb: files.push_back({path, detail::encode_glb(p)}); break;
      case Format::Gltf: files.push_back({path, detail::encode_gltf(p)}); break;
    }
    detail::write_atomically(files);
  } catch (const detail::Problem& e) {
    throw ExportError(fmt::format("cannot write '{}': {}", path, e.what()));
  }
}

mesh::Mesh read(const std::string& path, Format format) {
  const std::string bytes = detail::read_mesh_file(path);
  try {
    mesh::Mesh m;
    switch (format) {
      case Format::Obj: m = detail::decode_obj(bytes, path); break;
      case Format::Ply: m = detail::decode_ply(bytes); break;
      case Format::Stl: m = detail::decode_stl(bytes); break;
      case Format::Glb: m = detail::decode_glb(bytes); break;
      case Format::Gltf: m = detail::decode_gltf(bytes); break;
    }
    detail::check_read_mesh(m);
    return m;
  } catch (const detail::Problem& e) {
    throw ExportError(fmt::format("cannot read '{}': {}", path, e.what()));
  }
}

}  // namespace lsys::exporter
