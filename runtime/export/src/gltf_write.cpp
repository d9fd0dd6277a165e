// glTF writer: see gltf.hpp.
#include <algorithm>

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "formats.hpp"
#include "gltf.hpp"

namespace lsys::exporter::detail {

using namespace gltf;

std::string gltf::base64(std::string_view bytes) {
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  std::size_t i = 0;
  auto at = [&](std::size_t k) {
    return static_cast<std::uint32_t>(static_cast<unsigned char>(bytes[k]));
  };
  for (; i + 3 <= bytes.size(); i += 3) {
    std::uint32_t v = at(i) << 16 | at(i + 1) << 8 | at(i + 2);
    for (int s = 18; s >= 0; s -= 6) out.push_back(kBase64[(v >> s) & 63u]);
  }
  std::size_t left = bytes.size() - i;
  if (left > 0) {
    std::uint32_t v = at(i) << 16 | (left == 2 ? at(i + 1) << 8 : 0u);
    out.push_back(kBase64[(v >> 18) & 63u]);
    out.push_back(kBase64[(v >> 12) & 63u]);
    out.push_back(left == 2 ? kBase64[(v >> 6) & 63u] : '=');
    out.push_back('=');
  }
  return out;
}

namespace {

using nlohmann::ordered_json;

// The buffer: positions, normals, colours, indices.
std::string buffer_of(const mesh::Mesh& m) {
  std::string out;
  out.reserve(4 * (3 * m.positions.size() + m.indices.size()));
  for (float v : m.positions) put_f32(out, v);
  for (std::size_t v = 0; v < m.normals.size(); v += 3) {
    const float* n = m.normals.data() + v;
    // glTF requires unit normals: a zero (degenerate) one becomes +z.
    bool zero = n[0] == 0.0f && n[1] == 0.0f && n[2] == 0.0f;
    put_f32(out, n[0]);
    put_f32(out, n[1]);
    put_f32(out, zero ? 1.0f : n[2]);
  }
  for (float v : m.colors) put_f32(out, v);
  for (std::uint32_t i : m.indices) put_u32(out, i);
  return out;
}

// The one mesh: one triangle primitive over accessors 0-3 with material 0.
ordered_json mesh_of() {
  ordered_json attributes = ordered_json::object();
  attributes["POSITION"] = 0;
  attributes["NORMAL"] = 1;
  attributes["COLOR_0"] = 2;
  ordered_json primitive = ordered_json::object();
  primitive["attributes"] = attributes;
  primitive["indices"] = 3;
  primitive["material"] = 0;
  primitive["mode"] = 4;
  ordered_json mesh = ordered_json::object();
  mesh["name"] = "lsys";
  mesh["primitives"] = ordered_json::array({primitive});
  return mesh;
}

// The one material: white, so that the vertex colours show.
ordered_json material_of() {
  ordered_json pbr = ordered_json::object();
  pbr["baseColorFactor"] = ordered_json::array({1.0, 1.0, 1.0, 1.0});
  pbr["metallicFactor"] = 0.0;
  pbr["roughnessFactor"] = 0.9;
  ordered_json material = ordered_json::object();
  material["name"] = "lsys";
  material["pbrMetallicRoughness"] = pbr;
  return material;
}

// Positions (with the bounds glTF requires), normals, colours and indices.
ordered_json accessors_of(const mesh::Mesh& m) {
  std::size_t vertices = m.vertex_count();
  float lo[3], hi[3];
  for (int i = 0; i < 3; ++i) lo[i] = hi[i] = m.positions[i];
  for (std::size_t v = 0; v < vertices; ++v) {
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], m.positions[3 * v + i]);
      hi[i] = std::max(hi[i], m.positions[3 * v + i]);
    }
  }
  ordered_json position = {{"bufferView", 0},
                           {"componentType", kFloat},
                           {"count", vertices},
                           {"type", "VEC3"},
                           {"min", ordered_json::array({lo[0], lo[1], lo[2]})},
                           {"max", ordered_json::array({hi[0], hi[1], hi[2]})}};
  ordered_json normal = {
      {"bufferView", 1}, {"componentType", kFloat}, {"count", vertices}, {"type", "VEC3"}};
  ordered_json color = {
      {"bufferView", 2}, {"componentType", kFloat}, {"count", vertices}, {"type", "VEC3"}};
  ordered_json index = {{"bufferView", 3},
                        {"componentType", kUnsignedInt},
                        {"count", m.indices.size()},
                        {"type", "SCALAR"}};
  return ordered_json::array({position, normal, color, index});
}

// The buffer's four views, in the order buffer_of writes them.
ordered_json views_of(const mesh::Mesh& m) {
  std::size_t vec3_bytes = 12 * m.vertex_count();
  ordered_json views = ordered_json::array();
  for (std::size_t k = 0; k < 3; ++k) {
    views.push_back({{"buffer", 0},
                     {"byteOffset", k * vec3_bytes},
                     {"byteLength", vec3_bytes},
                     {"target", kArrayBuffer}});
  }
  views.push_back({{"buffer", 0},
                   {"byteOffset", 3 * vec3_bytes},
                   {"byteLength", 4 * m.indices.size()},
                   {"target", kElementArrayBuffer}});
  return views;
}

// The document; `uri` is the buffer's data URI (.gltf) or empty (.glb).
ordered_json document_of(const mesh::Mesh& m, std::size_t buffer_length, const std::string& uri) {
  ordered_json doc;
  doc["asset"] = {{"version", "2.0"}, {"generator", "lsys"}};
  doc["scene"] = 0;
  ordered_json scene = ordered_json::object();
  scene["name"] = "lsys";
  if (m.triangle_count() == 0) {
    doc["scenes"] = ordered_json::array({scene});
    return doc;
  }
  scene["nodes"] = ordered_json::array({0});
  doc["scenes"] = ordered_json::array({scene});
  ordered_json node = ordered_json::object();
  node["name"] = "lsys";
  node["mesh"] = 0;
  doc["nodes"] = ordered_json::array({node});
  doc["meshes"] = ordered_json::array({mesh_of()});
  doc["materials"] = ordered_json::array({material_of()});
  doc["accessors"] = accessors_of(m);
  doc["bufferViews"] = views_of(m);
  ordered_json buffer = {{"byteLength", buffer_length}};
  if (!uri.empty()) buffer["uri"] = uri;
  doc["buffers"] = ordered_json::array({buffer});
  return doc;
}

void check_size(std::size_t bytes) {
  if (bytes > 0xffffffffu - 64) fail("the mesh is too large for glTF (4 GiB)");
}

}  // namespace

std::string encode_glb(const mesh::Mesh& m) {
  std::string bin = m.triangle_count() > 0 ? buffer_of(m) : std::string();
  check_size(bin.size());
  std::string text = document_of(m, bin.size(), "").dump();
  text.resize((text.size() + 3) / 4 * 4, ' ');
  bin.resize((bin.size() + 3) / 4 * 4, '\0');
  std::size_t total = 12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size());
  check_size(total);
  std::string out;
  out.reserve(total);
  put_u32(out, kGlbMagic);
  put_u32(out, 2);
  put_u32(out, static_cast<std::uint32_t>(total));
  put_u32(out, static_cast<std::uint32_t>(text.size()));
  put_u32(out, kChunkJson);
  out += text;
  if (!bin.empty()) {
    put_u32(out, static_cast<std::uint32_t>(bin.size()));
    put_u32(out, kChunkBin);
    out += bin;
  }
  return out;
}

std::string encode_gltf(const mesh::Mesh& m) {
  std::string bin = m.triangle_count() > 0 ? buffer_of(m) : std::string();
  check_size(bin.size());
  std::string uri = bin.empty() ? std::string() : std::string(kDataUriPrefix) + base64(bin);
  return document_of(m, bin.size(), uri).dump();
}

}  // namespace lsys::exporter::detail
