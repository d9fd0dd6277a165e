// OBJ writer: see obj.hpp.
#include <filesystem>
#include <iterator>
#include <optional>
#include <unordered_map>

#include <fmt/format.h>

#include "formats.hpp"
#include "obj.hpp"

namespace lsys::exporter::detail {

using namespace obj;
namespace fs = std::filesystem;

namespace {

std::string material_name(std::uint32_t rgb) {
  return fmt::format("lsys_{:06x}", rgb);
}

std::uint32_t packed_color(const float* c) {
  return std::uint32_t{to_u8(c[0])} << 16 | std::uint32_t{to_u8(c[1])} << 8 | to_u8(c[2]);
}

}  // namespace

std::vector<OutputFile> encode_obj(const mesh::Mesh& m, const std::string& path) {
  fs::path mtl_path = fs::path(path).replace_extension(".mtl");
  if (mtl_path == fs::path(path)) fail("an OBJ file cannot be named .mtl");
  // A name with spaces is written as it is: readers (ours, Blender's, assimp's) take the rest
  // of the line, though the old spec reads several names there.
  std::string mtl_name = mtl_path.filename().string();

  fmt::memory_buffer obj;
  auto out = std::back_inserter(obj);
  std::size_t vertices = m.vertex_count();
  std::size_t triangles = m.triangle_count();
  fmt::format_to(out, "{}{} vertices, {} triangles\nmtllib {}\n", kObjHeader, vertices, triangles,
                 mtl_name);
  for (std::size_t v = 0; v < vertices; ++v) {
    const float* p = m.positions.data() + 3 * v;
    fmt::format_to(out, "v {} {} {}\n", p[0], p[1], p[2]);
  }
  for (std::size_t v = 0; v < vertices; ++v) {
    const float* n = m.normals.data() + 3 * v;
    fmt::format_to(out, "vn {} {} {}\n", n[0], n[1], n[2]);
  }
  std::vector<std::uint32_t> materials;  // in order of first use
  std::unordered_map<std::uint32_t, std::size_t> material_of;
  std::optional<std::uint32_t> current;
  for (std::size_t t = 0; t < triangles; ++t) {
    const std::uint32_t* i = m.indices.data() + 3 * t;
    std::uint32_t rgb = packed_color(m.colors.data() + 3 * i[0]);
    if (current != rgb) {
      if (material_of.emplace(rgb, materials.size()).second) materials.push_back(rgb);
      fmt::format_to(out, "usemtl {}\n", material_name(rgb));
      current = rgb;
    }
    fmt::format_to(out, "f {0}//{0} {1}//{1} {2}//{2}\n", i[0] + 1, i[1] + 1, i[2] + 1);
  }
  fmt::format_to(out, "{}\n", kObjEnd);

  fmt::memory_buffer mtl;
  auto mout = std::back_inserter(mtl);
  fmt::format_to(mout, "{}{}\n", kMtlHeader, materials.size());
  for (std::uint32_t rgb : materials) {
    float r = static_cast<float>(rgb >> 16) / 255.0f;
    float g = static_cast<float>((rgb >> 8) & 0xffu) / 255.0f;
    float b = static_cast<float>(rgb & 0xffu) / 255.0f;
    fmt::format_to(mout, "newmtl {}\nKa 0 0 0\nKd {} {} {}\nKs 0 0 0\nd 1\nillum 1\n",
                   material_name(rgb), r, g, b);
  }
  fmt::format_to(mout, "{}\n", kMtlEnd);
  // The library first: the OBJ never names a library that is not there yet.
  return {{mtl_path.string(), fmt::to_string(mtl)}, {path, fmt::to_string(obj)}};
}

}  // namespace lsys::exporter::detail
