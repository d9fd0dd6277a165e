// PLY. The writer writes binary_little_endian 1.0: vertex x y z nx ny nz (float) red green
// blue (uchar), face list uchar int vertex_indices. The reader reads the three encodings
// (ascii, binary little and big endian) with any property types; it takes x y z, nx ny nz and
// red green blue from the vertex element and vertex_indices (or vertex_index) from the face
// element, fan-triangulates polygons and skips every other element and property. Every count
// in the header is checked against the bytes left before anything is allocated for it.
#include <charconv>
#include <cmath>
#include <cstdint>
#include <vector>

#include <fmt/format.h>

#include "formats.hpp"
#include "lsys/core/ply.hpp"

namespace lsys::exporter::detail {

std::string encode_ply(const mesh::Mesh& m) {
  std::size_t vertices = m.vertex_count();
  std::size_t triangles = m.triangle_count();
  if (vertices > 0x7fffffffu) fail("PLY int indices hold at most 2^31 - 1 vertices");
  std::string out = fmt::format(
      "ply\n"
      "format binary_little_endian 1.0\n"
      "comment written by lsys\n"
      "element vertex {}\n"
      "property float x\nproperty float y\nproperty float z\n"
      "property float nx\nproperty float ny\nproperty float nz\n"
      "property uchar red\nproperty uchar green\nproperty uchar blue\n"
      "element face {}\n"
      "property list uchar int vertex_indices\n"
      "end_header\n",
      vertices, triangles);
  out.reserve(out.size() + 27 * vertices + 13 * triangles);
  for (std::size_t v = 0; v < vertices; ++v) {
    for (int i = 0; i < 3; ++i) put_f32(out, m.positions[3 * v + i]);
    for (int i = 0; i < 3; ++i) put_f32(out, m.normals[3 * v + i]);
    for (int i = 0; i < 3; ++i) put_u8(out, to_u8(m.colors[3 * v + i]));
  }
  for (std::size_t t = 0; t < triangles; ++t) {
    put_u8(out, 3);
    for (int i = 0; i < 3; ++i) put_i32(out, static_cast<std::int32_t>(m.indices[3 * t + i]));
  }
  return out;
}

namespace {

using core::ply::Element;
using core::ply::Encoding;
using core::ply::Header;
using core::ply::Property;
using core::ply::size_of;
using core::ply::Type;

Header parse_header(std::string_view bytes) {
  try {
    return core::ply::parse_header(bytes);
  } catch (const core::ply::HeaderError& e) {
    if (e.line == 0) fail(e.what());
    fail(fmt::format("header line {}: {}", e.line, e.what()));
  }
}

// The numbers of the body, one at a time, in either encoding.
class Values {
 public:
  Values(std::string_view bytes, std::size_t start, Encoding encoding)
      : bytes_(bytes), pos_(start), encoding_(encoding) {}

  std::size_t remaining() const { return bytes_.size() - pos_; }

  double next(Type t, const char* what) {
    return encoding_ == Encoding::Ascii ? next_text(what) : next_binary(t, what);
  }

 private:
  double next_text(const char* what) {
    while (pos_ < bytes_.size() && is_space(bytes_[pos_])) ++pos_;
    std::size_t start = pos_;
    while (pos_ < bytes_.size() && !is_space(bytes_[pos_])) ++pos_;
    if (pos_ == start) fail(fmt::format("truncated: no value left for {}", what));
    double v = 0;
    const char* first = bytes_.data() + start;
    const char* last = bytes_.data() + pos_;
    auto [p, ec] = std::from_chars(first, last, v);
    if (ec != std::errc() || p != last) {
      fail(fmt::format("bad number '{}' for {} at offset {}", std::string_view(first, last - first),
                       what, start));
    }
    return v;
  }

  double next_binary(Type t, const char* what) {
    std::size_t n = size_of(t);
    if (n > remaining()) {
      fail(fmt::format("truncated: {} needs {} bytes at offset {}, the file has {} left", what, n,
                       pos_, remaining()));
    }
    const double v = core::ply::load(bytes_.data() + pos_, t, core::ply::swapped(encoding_));
    pos_ += n;
    return v;
  }

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

  std::string_view bytes_;
  std::size_t pos_;
  Encoding encoding_;
};

// Fewest bytes (binary) or characters (ascii) one row of `e` takes.
std::uint64_t min_row_size(const Element& e, Encoding encoding) {
  std::uint64_t n = 0;
  for (const Property& p : e.properties) {
    if (encoding == Encoding::Ascii) {
      n += 1;
    } else {
      n += size_of(p.list ? p.count_type : p.type);
    }
  }
  return n;
}

// A list count or an index: a whole number in [0, limit].
std::uint32_t whole(double v, double limit, const char* what) {
  if (!(v >= 0 && v <= limit) || v != std::floor(v)) {
    fail(fmt::format("bad {} {}", what, v));
  }
  return static_cast<std::uint32_t>(v);
}

// Counts and vertex indices are read into 32 bits.
constexpr double kMaxWhole = 4294967295.0;

float channel(double v, Type t) {
  if (t == Type::U8) return static_cast<float>(v / 255.0);
  if (t == Type::U16) return static_cast<float>(v / 65535.0);
  return static_cast<float>(v);
}

std::uint32_t list_count(Values& in, const Property& p) {
  return whole(in.next(p.count_type, "a list count"), kMaxWhole, "list count");
}

void skip_list(Values& in, const Property& p) {
  std::uint32_t items = list_count(in, p);
  for (std::uint32_t k = 0; k < items; ++k) in.next(p.type, "a list item");
}

// Where each vertex property goes: 0-2 position, 3-5 normal, 6-8 colour, -1 skipped.
struct VertexLayout {
  std::vector<int> slot;
  bool has_normals = false;
  bool has_colors = false;
};

VertexLayout vertex_layout(const Element& e) {
  VertexLayout out;
  out.slot.assign(e.properties.size(), -1);
  int found[9] = {0};
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    const Property& p = e.properties[i];
    if (p.list) continue;
    static constexpr const char* kNames[9][3] = {{"x", "", ""},
                                                 {"y", "", ""},
                                                 {"z", "", ""},
                                                 {"nx", "", ""},
                                                 {"ny", "", ""},
                                                 {"nz", "", ""},
                                                 {"red", "r", "diffuse_red"},
                                                 {"green", "g", "diffuse_green"},
                                                 {"blue", "b", "diffuse_blue"}};
    for (int s = 0; s < 9; ++s) {
      for (const char* name : kNames[s]) {
        if (*name != '\0' && p.name == name && found[s] == 0) {
          out.slot[i] = s;
          found[s] = 1;
        }
      }
    }
  }
  if (!found[0] || !found[1] || !found[2]) fail("the vertex element has no x, y and z");
  out.has_normals = found[3] && found[4] && found[5];
  out.has_colors = found[6] && found[7] && found[8];
  return out;
}

void read_vertices(Values& in, const Element& e, std::size_t count, mesh::Mesh& m) {
  const VertexLayout layout = vertex_layout(e);
  m.positions.resize(3 * count);
  if (layout.has_normals) m.normals.resize(3 * count);
  if (layout.has_colors) m.colors.resize(3 * count);
  for (std::size_t v = 0; v < count; ++v) {
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      if (p.list) {
        skip_list(in, p);
        continue;
      }
      double value = in.next(p.type, "a vertex property");
      int s = layout.slot[i];
      if (s < 0) continue;
      if (s < 3) {
        m.positions[3 * v + s] = static_cast<float>(value);
      } else if (s < 6) {
        if (layout.has_normals) m.normals[3 * v + s - 3] = static_cast<float>(value);
      } else if (layout.has_colors) {
        m.colors[3 * v + s - 6] = channel(value, p.type);
      }
    }
  }
}

// The faces' vertex_indices (or vertex_index) lists, fan-triangulated.
void read_faces(Values& in, const Element& e, std::size_t count, mesh::Mesh& m) {
  int list = -1;
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    const Property& p = e.properties[i];
    if (p.list && list < 0 && (p.name == "vertex_indices" || p.name == "vertex_index")) {
      list = static_cast<int>(i);
    }
  }
  if (list < 0) fail("the face element has no vertex_indices list");
  m.indices.reserve(3 * count);
  std::vector<std::uint32_t> polygon;
  for (std::size_t f = 0; f < count; ++f) {
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      if (!p.list) {
        in.next(p.type, "a face property");
        continue;
      }
      std::uint32_t items = list_count(in, p);
      if (static_cast<int>(i) != list) {
        for (std::uint32_t k = 0; k < items; ++k) in.next(p.type, "a list item");
        continue;
      }
      if (items < 3) fail(fmt::format("face {} has {} vertices", f, items));
      polygon.clear();
      for (std::uint32_t k = 0; k < items; ++k) {
        polygon.push_back(whole(in.next(p.type, "a vertex index"), kMaxWhole, "vertex index"));
      }
      for (std::uint32_t k = 1; k + 1 < items; ++k) {
        m.indices.push_back(polygon[0]);
        m.indices.push_back(polygon[k]);
        m.indices.push_back(polygon[k + 1]);
      }
    }
  }
}

void skip_rows(Values& in, const Element& e, std::size_t count) {
  for (std::size_t r = 0; r < count; ++r) {
    for (const Property& p : e.properties) {
      if (p.list) {
        skip_list(in, p);
      } else {
        in.next(p.type, "a property");
      }
    }
  }
}

}  // namespace

mesh::Mesh decode_ply(std::string_view bytes) {
  Header h = parse_header(bytes);
  Values in(bytes, h.body, h.encoding);
  mesh::Mesh m;
  bool saw_vertices = false;
  for (const Element& e : h.elements) {
    std::uint64_t row = min_row_size(e, h.encoding);
    if (row == 0) continue;  // rows of nothing
    if (e.count > in.remaining() / row) {
      fail(fmt::format("truncated: {} {} elements need at least {} bytes, {} are left", e.count,
                       e.name, e.count * row, in.remaining()));
    }
    std::size_t count = static_cast<std::size_t>(e.count);
    if (e.name == "vertex" && !saw_vertices) {
      saw_vertices = true;
      read_vertices(in, e, count, m);
    } else if (e.name == "face") {
      read_faces(in, e, count, m);
    } else {
      skip_rows(in, e, count);
    }
  }
  if (!saw_vertices) fail("no vertex element");
  return m;
}

}  // namespace lsys::exporter::detail
