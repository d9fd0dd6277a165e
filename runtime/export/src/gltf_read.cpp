// glTF reader: see gltf.hpp.
#include <optional>

#include <nlohmann/json.hpp>

#include <fmt/format.h>

#include "formats.hpp"
#include "gltf.hpp"

namespace lsys::exporter::detail {

using namespace gltf;
using nlohmann::json;

std::string gltf::unbase64(std::string_view text) {
  int value[256];
  for (int& v : value) v = -1;
  for (int k = 0; k < 64; ++k) value[static_cast<unsigned char>(kBase64[k])] = k;
  while (!text.empty() && text.back() == '=') text.remove_suffix(1);
  if (text.size() % 4 == 1) fail("a base64 data URI of impossible length");
  std::string out;
  out.reserve(text.size() / 4 * 3 + 2);
  std::uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    int v = value[static_cast<unsigned char>(c)];
    if (v < 0)
      fail(fmt::format("a data URI with the non-base64 byte 0x{:02x}",
                       static_cast<unsigned>(static_cast<unsigned char>(c))));
    bits = bits << 6 | static_cast<std::uint32_t>(v);
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<char>((bits >> count) & 0xffu));
    }
  }
  return out;
}

namespace {

// Typed access to the document, each failure naming what it was looking for.
const json& member(const json& object, const char* key, const std::string& where) {
  if (!object.is_object()) fail(fmt::format("{} is not a JSON object", where));
  auto it = object.find(key);
  if (it == object.end()) fail(fmt::format("{} has no \"{}\"", where, key));
  return *it;
}

std::uint64_t whole(const json& j, const std::string& what) {
  if (!j.is_number_unsigned()) fail(fmt::format("{} is not a non-negative integer", what));
  return j.get<std::uint64_t>();
}

std::uint64_t whole_or(const json& object, const char* key, std::uint64_t otherwise,
                       const std::string& where) {
  auto it = object.find(key);
  return it == object.end() ? otherwise : whole(*it, fmt::format("{}.{}", where, key));
}

const json& item(const json& doc, const char* array, std::uint64_t index) {
  auto it = doc.find(array);
  if (it == doc.end() || !it->is_array()) fail(fmt::format("no \"{}\" array", array));
  if (index >= it->size()) {
    fail(fmt::format("{}[{}] does not exist ({} of them)", array, index, it->size()));
  }
  return (*it)[static_cast<std::size_t>(index)];
}

class Document {
 public:
  Document(const json& doc, std::optional<std::string_view> bin) : doc_(doc), bin_(bin) {
    const json& asset = member(doc_, "asset", "the document");
    const json& version = member(asset, "version", "asset");
    if (!version.is_string() || !version.get<std::string>().starts_with("2.")) {
      fail("not a glTF 2.0 file (asset.version)");
    }
    auto buffers = doc_.find("buffers");
    if (buffers != doc_.end()) {
      if (!buffers->is_array()) fail("\"buffers\" is not an array");
      buffers_.resize(buffers->size());
    }
  }

  // The accessor's elements as floats, `components` per element (VEC3 or VEC4 accepted
  // where `components` is 3 and `allow_vec4`; normalized unsigned bytes and shorts where
  // `allow_normalized`), VEC4 cut to three.
  std::vector<float> floats(std::uint64_t index, bool allow_vec4, bool allow_normalized) {
    Located a = locate(index);
    std::string where = fmt::format("accessors[{}]", index);
    if (a.components != 3 && !(allow_vec4 && a.components == 4)) {
      fail(fmt::format("{} is not VEC3", where));
    }
    bool ok = a.component_type == kFloat ||
              (allow_normalized && a.normalized &&
               (a.component_type == kUnsignedByte || a.component_type == kUnsignedShort));
    if (!ok) fail(fmt::format("{} has the unsupported component type {}", where, a.component_type));
    std::vector<float> out;
    out.reserve(3 * a.count);
    for (std::size_t e = 0; e < a.count; ++e) {
      const unsigned char* p = a.data + e * a.stride;
      for (int c = 0; c < 3; ++c) {
        switch (a.component_type) {
          case kFloat: out.push_back(load_f32(p + 4 * c)); break;
          case kUnsignedByte: out.push_back(static_cast<float>(p[c]) / 255.0f); break;
          default: out.push_back(static_cast<float>(load_u16(p + 2 * c)) / 65535.0f); break;
        }
      }
    }
    return out;
  }

  std::vector<std::uint32_t> indices(std::uint64_t index) {
    Located a = locate(index);
    std::string where = fmt::format("accessors[{}]", index);
    if (a.components != 1) fail(fmt::format("{} (indices) is not SCALAR", where));
    std::vector<std::uint32_t> out;
    out.reserve(a.count);
    for (std::size_t e = 0; e < a.count; ++e) {
      const unsigned char* p = a.data + e * a.stride;
      switch (a.component_type) {
        case kUnsignedByte: out.push_back(p[0]); break;
        case kUnsignedShort: out.push_back(load_u16(p)); break;
        case kUnsignedInt: out.push_back(load_u32(p)); break;
        default:
          fail(fmt::format("{} (indices) has the component type {}", where, a.component_type));
      }
    }
    return out;
  }

 private:
  struct Located {
    const unsigned char* data;
    std::size_t count;
    std::size_t stride;
    int component_type;
    int components;
    bool normalized;
  };

  Located locate(std::uint64_t index) {
    std::string where = fmt::format("accessors[{}]", index);
    const json& a = item(doc_, "accessors", index);
    if (!a.is_object()) fail(fmt::format("{} is not an object", where));
    if (a.contains("sparse")) fail(fmt::format("{} is sparse, which is not supported", where));
    if (!a.contains("bufferView")) fail(fmt::format("{} has no bufferView", where));
    Located out{};
    std::uint64_t type = whole(member(a, "componentType", where), where + ".componentType");
    std::size_t component_size = 0;
    switch (type) {
      case 5120:
      case kUnsignedByte: component_size = 1; break;
      case 5122:
      case kUnsignedShort: component_size = 2; break;
      case kUnsignedInt:
      case kFloat: component_size = 4; break;
      default: fail(fmt::format("{} has the unknown componentType {}", where, type));
    }
    out.component_type = static_cast<int>(type);
    const json& t = member(a, "type", where);
    std::string name = t.is_string() ? t.get<std::string>() : "";
    if (name == "SCALAR") {
      out.components = 1;
    } else if (name == "VEC2") {
      out.components = 2;
    } else if (name == "VEC3") {
      out.components = 3;
    } else if (name == "VEC4") {
      out.components = 4;
    } else {
      // Not t.dump(): an arbitrarily nested value would recurse as deep.
      fail(fmt::format("{} has the unsupported type '{}'", where, t.is_string() ? name : "?"));
    }
    auto normalized = a.find("normalized");
    out.normalized = normalized != a.end() && normalized->is_boolean() && normalized->get<bool>();
    std::uint64_t count = whole(member(a, "count", where), where + ".count");
    std::uint64_t offset = whole_or(a, "byteOffset", 0, where);

    std::uint64_t view_index = whole(member(a, "bufferView", where), where + ".bufferView");
    std::string view_where = fmt::format("bufferViews[{}]", view_index);
    const json& view = item(doc_, "bufferViews", view_index);
    std::uint64_t buffer_index = whole(member(view, "buffer", view_where), view_where + ".buffer");
    std::uint64_t view_offset = whole_or(view, "byteOffset", 0, view_where);
    std::uint64_t view_length =
        whole(member(view, "byteLength", view_where), view_where + ".byteLength");
    std::string_view buffer = buffer_bytes(buffer_index);
    if (view_offset > buffer.size() || view_length > buffer.size() - view_offset) {
      fail(fmt::format("{} (bytes {} to {}) lies outside buffers[{}] ({} bytes)", view_where,
                       view_offset, view_offset + view_length, buffer_index, buffer.size()));
    }
    std::uint64_t element = component_size * static_cast<std::uint64_t>(out.components);
    std::uint64_t stride = whole_or(view, "byteStride", element, view_where);
    if (stride < element) fail(fmt::format("{}.byteStride is below the element size", view_where));
    if (count > 0) {
      // offset + (count - 1) * stride + element <= view_length, without overflow.
      if (offset > view_length || element > view_length - offset ||
          (count - 1) > (view_length - offset - element) / stride) {
        fail(fmt::format("{} ({} elements from byte {}) overruns {} ({} bytes)", where, count,
                         offset, view_where, view_length));
      }
    }
    out.data = reinterpret_cast<const unsigned char*>(buffer.data()) + view_offset + offset;
    out.count = static_cast<std::size_t>(count);
    out.stride = static_cast<std::size_t>(stride);
    return out;
  }

  std::string_view buffer_bytes(std::uint64_t index) {
    std::string where = fmt::format("buffers[{}]", index);
    const json& b = item(doc_, "buffers", index);
    std::uint64_t length = whole(member(b, "byteLength", where), where + ".byteLength");
    std::optional<std::string>& decoded = buffers_[static_cast<std::size_t>(index)];
    std::string_view data;
    auto uri = b.find("uri");
    if (uri == b.end()) {
      if (index != 0 || !bin_) fail(fmt::format("{} has no uri and there is no BIN chunk", where));
      data = *bin_;
    } else {
      if (!uri->is_string()) fail(fmt::format("{}.uri is not a string", where));
      if (!decoded) {
        const std::string& text = uri->get_ref<const std::string&>();
        std::size_t comma = text.find(',');
        if (!text.starts_with("data:") || comma == std::string::npos ||
            std::string_view(text).substr(0, comma).find(";base64") == std::string_view::npos) {
          fail(
              fmt::format("{} is not a base64 data URI (external files are not supported)", where));
        }
        decoded = unbase64(std::string_view(text).substr(comma + 1));
      }
      data = *decoded;
    }
    if (length > data.size()) {
      fail(fmt::format("{} says {} bytes, it holds {}", where, length, data.size()));
    }
    return data.substr(0, static_cast<std::size_t>(length));
  }

  const json& doc_;
  std::optional<std::string_view> bin_;
  std::vector<std::optional<std::string>> buffers_;
};

// One primitive's own normals and colours, kept apart until every primitive has been read
// and it is known whether all have normals and whether any has colours.
struct Part {
  std::size_t vertices = 0;
  std::vector<float> normals, colors;
};

// The primitive at `where`: its positions and (offset) indices go straight into `m`.
Part read_primitive(Document& d, const json& p, const std::string& where, mesh::Mesh& m,
                    bool& all_normals, bool& any_colors) {
  std::uint64_t mode = whole_or(p, "mode", 4, where);
  if (mode != 4) fail(fmt::format("{} has mode {}, not triangles", where, mode));
  const json& attributes = member(p, "attributes", where);
  std::string attr_where = where + ".attributes";
  std::vector<float> positions = d.floats(
      whole(member(attributes, "POSITION", attr_where), attr_where + ".POSITION"), false, false);
  std::size_t vertices = positions.size() / 3;
  Part part;
  part.vertices = vertices;
  auto normal = attributes.find("NORMAL");
  if (normal != attributes.end()) {
    part.normals = d.floats(whole(*normal, attr_where + ".NORMAL"), false, false);
    if (part.normals.size() != positions.size()) {
      fail(fmt::format("{}: NORMAL and POSITION counts differ", where));
    }
  } else {
    all_normals = false;
  }
  auto color = attributes.find("COLOR_0");
  if (color != attributes.end()) {
    part.colors = d.floats(whole(*color, attr_where + ".COLOR_0"), true, true);
    if (part.colors.size() != positions.size()) {
      fail(fmt::format("{}: COLOR_0 and POSITION counts differ", where));
    }
    any_colors = true;
  }
  std::vector<std::uint32_t> indices;
  auto index = p.find("indices");
  if (index != p.end()) {
    indices = d.indices(whole(*index, where + ".indices"));
  } else {
    indices.resize(vertices);
    for (std::size_t i = 0; i < vertices; ++i) indices[i] = static_cast<std::uint32_t>(i);
  }
  if (indices.size() % 3 != 0) {
    fail(fmt::format("{} has {} indices, not a multiple of 3", where, indices.size()));
  }
  std::size_t base = m.vertex_count();
  if (base + vertices > 0xffffffffu) fail("too many vertices for 32-bit indices");
  for (std::uint32_t i : indices) {
    if (i >= vertices) {
      fail(fmt::format("{} uses vertex {} of {}", where, i, vertices));
    }
    m.indices.push_back(static_cast<std::uint32_t>(base + i));
  }
  m.positions.insert(m.positions.end(), positions.begin(), positions.end());
  return part;
}

// Normals when every part has them; colours when any has them, white for the others.
void add_parts(const std::vector<Part>& parts, bool all_normals, bool any_colors, mesh::Mesh& m) {
  for (const Part& part : parts) {
    if (all_normals) m.normals.insert(m.normals.end(), part.normals.begin(), part.normals.end());
    if (any_colors) {
      if (part.colors.empty()) {
        m.colors.resize(m.colors.size() + 3 * part.vertices, 1.0f);
      } else {
        m.colors.insert(m.colors.end(), part.colors.begin(), part.colors.end());
      }
    }
  }
}

// `file_size` bounds what the primitives may add up to: several primitives can share one
// accessor, and a small file must not expand into an allocation the machine cannot make.
mesh::Mesh decode_document(std::string_view text, std::optional<std::string_view> bin,
                           std::size_t file_size) {
  const std::uint64_t budget = 64 * std::uint64_t{file_size} + (1u << 20);
  json doc;
  try {
    doc = json::parse(text.begin(), text.end());
  } catch (const json::exception& e) {
    fail(fmt::format("malformed JSON: {}", e.what()));
  }
  try {
    Document d(doc, bin);
    mesh::Mesh m;
    bool all_normals = true;
    bool any_colors = false;
    std::vector<Part> parts;
    auto meshes = doc.find("meshes");
    if (meshes == doc.end()) return m;
    if (!meshes->is_array()) fail("\"meshes\" is not an array");
    for (std::size_t mi = 0; mi < meshes->size(); ++mi) {
      std::string mesh_where = fmt::format("meshes[{}]", mi);
      const json& primitives = member((*meshes)[mi], "primitives", mesh_where);
      if (!primitives.is_array()) fail(fmt::format("{}.primitives is not an array", mesh_where));
      for (std::size_t pi = 0; pi < primitives.size(); ++pi) {
        std::string where = fmt::format("{}.primitives[{}]", mesh_where, pi);
        parts.push_back(read_primitive(d, primitives[pi], where, m, all_normals, any_colors));
        if (4 * (3 * std::uint64_t{m.positions.size()} + m.indices.size()) > budget) {
          fail("the primitives add up to far more data than the file holds");
        }
      }
    }
    add_parts(parts, all_normals, any_colors, m);
    return m;
  } catch (const json::exception& e) {
    fail(fmt::format("malformed glTF: {}", e.what()));
  }
}

}  // namespace

mesh::Mesh decode_glb(std::string_view bytes) {
  if (bytes.size() < 12) {
    fail(fmt::format("truncated: {} bytes, a GLB header takes 12", bytes.size()));
  }
  Cursor in(bytes);
  if (in.u32("the magic") != kGlbMagic) fail("not a GLB file (bad magic)");
  std::uint32_t version = in.u32("the version");
  if (version != 2) fail(fmt::format("GLB version {}, not 2", version));
  std::uint32_t length = in.u32("the length");
  if (length != bytes.size()) {
    fail(fmt::format("the header says {} bytes, the file has {}{}", length, bytes.size(),
                     length > bytes.size() ? " (truncated)" : ""));
  }
  std::optional<std::string_view> text, bin;
  for (int chunk = 0; in.remaining() > 0; ++chunk) {
    std::uint32_t chunk_length = in.u32("a chunk length");
    std::uint32_t type = in.u32("a chunk type");
    std::string_view data = in.take(chunk_length, "a chunk");
    if (chunk == 0) {
      if (type != kChunkJson) fail("the first chunk is not JSON");
      text = data;
    } else if (chunk == 1 && type == kChunkBin) {
      bin = data;
    }
  }
  if (!text) fail("no JSON chunk");
  // Spaces pad the chunk; tolerate the zeros some writers use.
  while (!text->empty() && (text->back() == ' ' || text->back() == '\0')) text->remove_suffix(1);
  return decode_document(*text, bin, bytes.size());
}

mesh::Mesh decode_gltf(std::string_view bytes) {
  return decode_document(bytes, std::nullopt, bytes.size());
}

}  // namespace lsys::exporter::detail
