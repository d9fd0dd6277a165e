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
#include <array>
#include <charconv>
#include <filesystem>
#include <iterator>
#include <map>
#include <optional>
#include <unordered_map>

#include <fmt/format.h>

#include "formats.hpp"

namespace lsys::exporter::detail {

namespace fs = std::filesystem;

namespace {

constexpr std::string_view kObjHeader = "# lsys mesh: ";
constexpr std::string_view kObjEnd = "# end of lsys mesh";
constexpr std::string_view kMtlHeader = "# lsys materials: ";
constexpr std::string_view kMtlEnd = "# end of lsys materials";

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

namespace {

// Lines without their end of line, numbered from 1.
class Lines {
 public:
  explicit Lines(std::string_view text) : text_(text) {}

  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    std::size_t end = text_.find('\n', pos_);
    if (end == std::string_view::npos) end = text_.size();
    line = text_.substr(pos_, end - pos_);
    pos_ = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    ++number_;
    return true;
  }
  std::size_t number() const { return number_; }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && is_blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && is_blank(s.back())) s.remove_suffix(1);
  return s;
}

// What follows the first word of a line, comment removed and trimmed (a file or material
// name, which may contain spaces).
std::string_view rest_of(std::string_view line, std::string_view first_word) {
  std::string_view rest =
      line.substr(static_cast<std::size_t>(first_word.data() - line.data()) + first_word.size());
  std::size_t hash = rest.find('#');
  if (hash != std::string_view::npos) rest = rest.substr(0, hash);
  return trimmed(rest);
}

// The words of a line, comments removed.
std::vector<std::string_view> words_of(std::string_view line) {
  std::size_t hash = line.find('#');
  if (hash != std::string_view::npos) line = line.substr(0, hash);
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && is_blank(line[i])) ++i;
    std::size_t start = i;
    while (i < line.size() && !is_blank(line[i])) ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

std::optional<float> number(std::string_view w) {
  float v = 0;
  auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
  if (ec != std::errc() || p != w.data() + w.size()) return std::nullopt;
  return v;
}

template <typename Int>
std::optional<Int> integer(std::string_view w) {
  Int v = 0;
  auto [p, ec] = std::from_chars(w.data(), w.data() + w.size(), v);
  if (ec != std::errc() || p != w.data() + w.size()) return std::nullopt;
  return v;
}

// "# lsys ...: <count> <word>, <count> <word>" → the counts.
std::vector<std::uint64_t> header_counts(std::string_view rest) {
  std::vector<std::uint64_t> counts;
  for (std::string_view w : words_of(rest)) {
    if (auto n = integer<std::uint64_t>(w)) counts.push_back(*n);
  }
  return counts;
}

struct Material {
  std::optional<std::array<float, 3>> kd;
};

void read_library(const fs::path& path, std::map<std::string, Material, std::less<>>& out) {
  std::string bytes;
  try {
    bytes = read_file(path.string());
  } catch (const Problem& e) {
    fail(fmt::format("material library '{}': {}", path.string(), e.what()));
  }
  auto bad = [&](std::size_t line, const std::string& what) {
    fail(fmt::format("material library '{}': line {}: {}", path.string(), line, what));
  };
  Lines lines(bytes);
  std::string_view line;
  std::optional<std::uint64_t> declared;
  bool ended = false;
  std::uint64_t defined = 0;
  Material* current = nullptr;
  while (lines.next(line)) {
    if (lines.number() == 1 && line.starts_with(kMtlHeader)) {
      std::vector<std::uint64_t> c = header_counts(line.substr(kMtlHeader.size()));
      if (c.size() != 1) bad(1, "malformed lsys header");
      declared = c[0];
      continue;
    }
    if (line == kMtlEnd) {
      ended = true;
      continue;
    }
    std::vector<std::string_view> w = words_of(line);
    if (w.empty()) continue;
    if (ended && declared) bad(lines.number(), "text after the end line");
    if (w[0] == "newmtl") {
      std::string_view rest = rest_of(line, w[0]);
      if (rest.empty()) bad(lines.number(), "newmtl without a name");
      current = &out[std::string(rest)];
      ++defined;
    } else if (w[0] == "Kd") {
      if (current == nullptr) bad(lines.number(), "Kd before any newmtl");
      if (w.size() != 4) bad(lines.number(), "expected 'Kd r g b'");
      std::array<float, 3> kd{};
      for (int i = 0; i < 3; ++i) {
        auto v = number(w[1 + i]);
        if (!v) bad(lines.number(), fmt::format("bad number '{}'", w[1 + i]));
        kd[i] = *v;
      }
      current->kd = kd;
    }
  }
  if (declared) {
    if (!ended) fail(fmt::format("material library '{}': truncated: no end line", path.string()));
    if (defined != *declared) {
      fail(fmt::format("material library '{}': {} materials where the header says {}",
                       path.string(), defined, *declared));
    }
  }
}

// A face corner: 0-based vertex and normal (-1: none).
struct Corner {
  std::int64_t v;
  std::int64_t n;
};

}  // namespace

mesh::Mesh decode_obj(std::string_view bytes, const std::string& path) {
  std::vector<float> positions, vertex_colors, normals;
  std::vector<bool> has_vertex_color;
  std::vector<Corner> corners;         // three per triangle
  std::vector<int> triangle_material;  // -1: none
  std::map<std::string, Material, std::less<>> library;
  std::vector<const Material*> used;  // by triangle_material
  std::map<std::string, int, std::less<>> used_index;
  int material = -1;
  bool any_vertex_color = false;
  std::size_t statements = 0;
  std::optional<std::vector<std::uint64_t>> declared;
  bool ended = false;

  Lines lines(bytes);
  std::string_view line;
  auto bad = [&](const std::string& what) {
    fail(fmt::format("line {}: {}", lines.number(), what));
  };
  std::vector<std::int64_t> polygon_v, polygon_n;
  while (lines.next(line)) {
    if (lines.number() == 1 && line.starts_with(kObjHeader)) {
      declared = header_counts(line.substr(kObjHeader.size()));
      if (declared->size() != 2) bad("malformed lsys header");
      continue;
    }
    if (line == kObjEnd) {
      ended = true;
      continue;
    }
    std::vector<std::string_view> w = words_of(line);
    if (w.empty()) continue;
    if (ended && declared) bad("text after the end line");
    std::string_view key = w[0];
    if (key == "v") {
      if (w.size() != 4 && w.size() != 5 && w.size() != 7) bad("expected 'v x y z [r g b]'");
      float c[6];  // x y z, then w or r g b
      for (std::size_t i = 1; i < w.size(); ++i) {
        auto value = number(w[i]);
        if (!value) bad(fmt::format("bad number '{}'", w[i]));
        c[i - 1] = *value;
      }
      positions.insert(positions.end(), c, c + 3);
      bool colored = w.size() == 7;
      has_vertex_color.push_back(colored);
      any_vertex_color = any_vertex_color || colored;
      if (colored) {
        vertex_colors.insert(vertex_colors.end(), c + 3, c + 6);
      } else {
        vertex_colors.insert(vertex_colors.end(), 3, 1.0f);
      }
    } else if (key == "vn") {
      if (w.size() != 4) bad("expected 'vn x y z'");
      for (int i = 1; i <= 3; ++i) {
        auto value = number(w[i]);
        if (!value) bad(fmt::format("bad number '{}'", w[i]));
        normals.push_back(*value);
      }
    } else if (key == "f") {
      if (w.size() < 4) bad("a face needs at least three vertices");
      polygon_v.clear();
      polygon_n.clear();
      std::int64_t vertex_count = static_cast<std::int64_t>(positions.size() / 3);
      std::int64_t normal_count = static_cast<std::int64_t>(normals.size() / 3);
      for (std::size_t i = 1; i < w.size(); ++i) {
        std::string_view ref = w[i];
        std::size_t slash1 = ref.find('/');
        std::string_view vs = ref.substr(0, slash1);
        std::string_view ns;
        if (slash1 != std::string_view::npos) {
          std::size_t slash2 = ref.find('/', slash1 + 1);
          if (slash2 != std::string_view::npos) ns = ref.substr(slash2 + 1);
        }
        auto resolve = [&](std::string_view s, std::int64_t count, const char* what) {
          auto index = integer<std::int64_t>(s);
          if (!index || *index == 0) bad(fmt::format("bad {} index '{}' in '{}'", what, s, ref));
          // Negative: relative to the end so far; positive: 1-based, checked at the end.
          std::int64_t r = *index < 0 ? count + *index : *index - 1;
          if (r < 0) bad(fmt::format("{} index {} before the first {}", what, *index, what));
          return r;
        };
        polygon_v.push_back(resolve(vs, vertex_count, "vertex"));
        polygon_n.push_back(ns.empty() ? -1 : resolve(ns, normal_count, "normal"));
      }
      for (std::size_t k = 1; k + 1 < polygon_v.size(); ++k) {
        for (std::size_t c : {std::size_t{0}, k, k + 1})
          corners.push_back({polygon_v[c], polygon_n[c]});
        triangle_material.push_back(material);
      }
    } else if (key == "mtllib") {
      std::string_view name = rest_of(line, w[0]);
      if (name.empty()) bad("mtllib without a file name");
      read_library(fs::path(path).parent_path() / fs::path(name), library);
    } else if (key == "usemtl") {
      if (w.size() != 2) bad("expected 'usemtl <name>'");
      auto found = library.find(w[1]);
      if (found == library.end()) bad(fmt::format("unknown material '{}'", w[1]));
      auto [slot, fresh] = used_index.emplace(std::string(w[1]), static_cast<int>(used.size()));
      if (fresh) used.push_back(&found->second);
      material = slot->second;
    } else if (key == "vt" || key == "vp" || key == "o" || key == "g" || key == "s" || key == "l" ||
               key == "p") {
      // Not part of a Mesh.
    } else {
      continue;  // unknown statements are not counted
    }
    ++statements;
  }
  if (statements == 0) fail("no OBJ statements (an empty or truncated file)");

  std::size_t vertex_count = positions.size() / 3;
  std::size_t normal_count = normals.size() / 3;
  std::size_t triangle_count = corners.size() / 3;
  if (declared) {
    if (!ended) fail("truncated: no end line");
    if ((*declared)[0] != vertex_count || (*declared)[1] != triangle_count) {
      fail(fmt::format("{} vertices and {} triangles where the header says {} and {}", vertex_count,
                       triangle_count, (*declared)[0], (*declared)[1]));
    }
  }
  for (std::size_t i = 0; i < corners.size(); ++i) {
    const Corner& c = corners[i];
    if (static_cast<std::uint64_t>(c.v) >= vertex_count) {
      fail(fmt::format("triangle {} uses vertex {} of {}", i / 3, c.v + 1, vertex_count));
    }
    if (c.n >= 0 && static_cast<std::uint64_t>(c.n) >= normal_count) {
      fail(fmt::format("triangle {} uses normal {} of {}", i / 3, c.n + 1, normal_count));
    }
  }
  if (vertex_count + corners.size() > 0xffffffffu) fail("too many vertices for 32-bit indices");

  // Mesh vertices: vertex v with the first normal it is used with keeps number v; another
  // normal makes a copy.
  constexpr std::int64_t kUnused = -2;
  std::vector<std::int64_t> normal_of(vertex_count, kUnused);
  std::vector<std::uint32_t> source_of;  // the OBJ vertex of each copy
  std::vector<std::int64_t> copy_normal;
  std::map<std::pair<std::int64_t, std::int64_t>, std::uint32_t> copies;
  mesh::Mesh m;
  m.indices.reserve(corners.size());
  for (const Corner& c : corners) {
    std::int64_t& n = normal_of[static_cast<std::size_t>(c.v)];
    if (n == kUnused) n = c.n;
    if (n == c.n) {
      m.indices.push_back(static_cast<std::uint32_t>(c.v));
      continue;
    }
    auto [it, fresh] = copies.emplace(std::pair{c.v, c.n},
                                      static_cast<std::uint32_t>(vertex_count + source_of.size()));
    if (fresh) {
      source_of.push_back(static_cast<std::uint32_t>(c.v));
      copy_normal.push_back(c.n);
    }
    m.indices.push_back(it->second);
  }
  std::size_t total = vertex_count + source_of.size();
  auto source = [&](std::size_t v) { return v < vertex_count ? v : source_of[v - vertex_count]; };

  m.positions.resize(3 * total);
  for (std::size_t v = 0; v < total; ++v) {
    for (int i = 0; i < 3; ++i) m.positions[3 * v + i] = positions[3 * source(v) + i];
  }

  // Normals when every vertex has one; an unused vertex takes the normal of its number.
  bool all_normals = normal_count > 0;
  std::vector<std::int64_t> normal_index(total);
  for (std::size_t v = 0; v < total && all_normals; ++v) {
    std::int64_t n = v < vertex_count ? normal_of[v] : copy_normal[v - vertex_count];
    if (n == kUnused) n = v < normal_count ? static_cast<std::int64_t>(v) : -1;
    normal_index[v] = n;
    if (n < 0) all_normals = false;
  }
  if (all_normals) {
    m.normals.resize(3 * total);
    for (std::size_t v = 0; v < total; ++v) {
      for (int i = 0; i < 3; ++i) {
        m.normals[3 * v + i] = normals[3 * static_cast<std::size_t>(normal_index[v]) + i];
      }
    }
  }

  // Colours.
  bool any_material_color = false;
  for (const Material* mat : used) any_material_color = any_material_color || mat->kd.has_value();
  if (any_vertex_color || any_material_color) {
    std::vector<const std::array<float, 3>*> first(total, nullptr), any(total, nullptr);
    for (std::size_t t = 0; t < triangle_count; ++t) {
      int mat = triangle_material[t];
      if (mat < 0 || !used[static_cast<std::size_t>(mat)]->kd) continue;
      const std::array<float, 3>* kd = &*used[static_cast<std::size_t>(mat)]->kd;
      std::uint32_t a = m.indices[3 * t];
      if (first[a] == nullptr) first[a] = kd;
      for (int k = 1; k < 3; ++k) {
        std::uint32_t b = m.indices[3 * t + k];
        if (any[b] == nullptr) any[b] = kd;
      }
    }
    m.colors.resize(3 * total);
    for (std::size_t v = 0; v < total; ++v) {
      std::size_t s = source(v);
      const std::array<float, 3>* kd = first[v] != nullptr ? first[v] : any[v];
      for (int i = 0; i < 3; ++i) {
        float c = 1.0f;
        if (has_vertex_color[s]) {
          c = vertex_colors[3 * s + i];
        } else if (kd != nullptr) {
          c = (*kd)[i];
        }
        m.colors[3 * v + i] = c;
      }
    }
  }
  return m;
}

}  // namespace lsys::exporter::detail
