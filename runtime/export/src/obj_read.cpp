// OBJ reader: see obj.hpp.
#include <array>
#include <charconv>
#include <filesystem>
#include <map>
#include <optional>
#include <utility>

#include <fmt/format.h>

#include "formats.hpp"
#include "lsys/core/files.hpp"
#include "obj.hpp"

namespace lsys::exporter::detail {

using namespace obj;
namespace fs = std::filesystem;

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
    bytes = read_mesh_file(path.string());
  } catch (const core::ReadError& e) {
    fail(fmt::format("material library '{}': {}", path.string(), e.reason));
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

// What the statements of an OBJ file say, in file order.
struct ObjData {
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
};

[[noreturn]] void bad_line(std::size_t line, const std::string& what) {
  fail(fmt::format("line {}: {}", line, what));
}

// v x y z [w | r g b]
void read_vertex(ObjData& d, const std::vector<std::string_view>& w, std::size_t line) {
  if (w.size() != 4 && w.size() != 5 && w.size() != 7) bad_line(line, "expected 'v x y z [r g b]'");
  float c[6];  // x y z, then w or r g b
  for (std::size_t i = 1; i < w.size(); ++i) {
    auto value = number(w[i]);
    if (!value) bad_line(line, fmt::format("bad number '{}'", w[i]));
    c[i - 1] = *value;
  }
  d.positions.insert(d.positions.end(), c, c + 3);
  bool colored = w.size() == 7;
  d.has_vertex_color.push_back(colored);
  d.any_vertex_color = d.any_vertex_color || colored;
  if (colored) {
    d.vertex_colors.insert(d.vertex_colors.end(), c + 3, c + 6);
  } else {
    d.vertex_colors.insert(d.vertex_colors.end(), 3, 1.0f);
  }
}

// vn x y z
void read_normal(ObjData& d, const std::vector<std::string_view>& w, std::size_t line) {
  if (w.size() != 4) bad_line(line, "expected 'vn x y z'");
  for (int i = 1; i <= 3; ++i) {
    auto value = number(w[i]);
    if (!value) bad_line(line, fmt::format("bad number '{}'", w[i]));
    d.normals.push_back(*value);
  }
}

// One index of the face corner `ref`, 0-based. Negative: relative to the `count` read so far;
// positive: 1-based, checked at the end.
std::int64_t corner_index(std::string_view s, std::int64_t count, const char* what,
                          std::string_view ref, std::size_t line) {
  auto index = integer<std::int64_t>(s);
  if (!index || *index == 0) bad_line(line, fmt::format("bad {} index '{}' in '{}'", what, s, ref));
  std::int64_t r = *index < 0 ? count + *index : *index - 1;
  if (r < 0) bad_line(line, fmt::format("{} index {} before the first {}", what, *index, what));
  return r;
}

// f v[/t[/n]] ...: a polygon, fan-triangulated.
void read_face(ObjData& d, const std::vector<std::string_view>& w, std::size_t line) {
  if (w.size() < 4) bad_line(line, "a face needs at least three vertices");
  std::vector<std::int64_t> polygon_v, polygon_n;
  std::int64_t vertex_count = static_cast<std::int64_t>(d.positions.size() / 3);
  std::int64_t normal_count = static_cast<std::int64_t>(d.normals.size() / 3);
  for (std::size_t i = 1; i < w.size(); ++i) {
    std::string_view ref = w[i];
    std::size_t slash1 = ref.find('/');
    std::string_view vs = ref.substr(0, slash1);
    std::string_view ns;
    if (slash1 != std::string_view::npos) {
      std::size_t slash2 = ref.find('/', slash1 + 1);
      if (slash2 != std::string_view::npos) ns = ref.substr(slash2 + 1);
    }
    polygon_v.push_back(corner_index(vs, vertex_count, "vertex", ref, line));
    polygon_n.push_back(ns.empty() ? -1 : corner_index(ns, normal_count, "normal", ref, line));
  }
  for (std::size_t k = 1; k + 1 < polygon_v.size(); ++k) {
    for (std::size_t c : {std::size_t{0}, k, k + 1})
      d.corners.push_back({polygon_v[c], polygon_n[c]});
    d.triangle_material.push_back(d.material);
  }
}

// usemtl name: a material of a library read before.
void use_material(ObjData& d, const std::vector<std::string_view>& w, std::size_t line) {
  if (w.size() != 2) bad_line(line, "expected 'usemtl <name>'");
  auto found = d.library.find(w[1]);
  if (found == d.library.end()) bad_line(line, fmt::format("unknown material '{}'", w[1]));
  auto [slot, fresh] = d.used_index.emplace(std::string(w[1]), static_cast<int>(d.used.size()));
  if (fresh) d.used.push_back(&found->second);
  d.material = slot->second;
}

// One statement; false for an unknown one, which is not counted.
bool read_statement(ObjData& d, std::string_view line, const std::vector<std::string_view>& w,
                    std::size_t number, const std::string& path) {
  std::string_view key = w[0];
  if (key == "v") {
    read_vertex(d, w, number);
  } else if (key == "vn") {
    read_normal(d, w, number);
  } else if (key == "f") {
    read_face(d, w, number);
  } else if (key == "mtllib") {
    std::string_view name = rest_of(line, w[0]);
    if (name.empty()) bad_line(number, "mtllib without a file name");
    read_library(fs::path(path).parent_path() / fs::path(name), d.library);
  } else if (key == "usemtl") {
    use_material(d, w, number);
  } else if (key == "vt" || key == "vp" || key == "o" || key == "g" || key == "s" || key == "l" ||
             key == "p") {
    // Not part of a Mesh.
  } else {
    return false;
  }
  return true;
}

ObjData read_statements(std::string_view bytes, const std::string& path) {
  ObjData d;
  Lines lines(bytes);
  std::string_view line;
  while (lines.next(line)) {
    if (lines.number() == 1 && line.starts_with(kObjHeader)) {
      d.declared = header_counts(line.substr(kObjHeader.size()));
      if (d.declared->size() != 2) bad_line(lines.number(), "malformed lsys header");
      continue;
    }
    if (line == kObjEnd) {
      d.ended = true;
      continue;
    }
    std::vector<std::string_view> w = words_of(line);
    if (w.empty()) continue;
    if (d.ended && d.declared) bad_line(lines.number(), "text after the end line");
    if (read_statement(d, line, w, lines.number(), path)) ++d.statements;
  }
  return d;
}

// The file is whole (its header's counts, its end line) and its faces use what it defines.
void check_complete(const ObjData& d) {
  if (d.statements == 0) fail("no OBJ statements (an empty or truncated file)");
  std::size_t vertex_count = d.positions.size() / 3;
  std::size_t normal_count = d.normals.size() / 3;
  std::size_t triangle_count = d.corners.size() / 3;
  if (d.declared) {
    if (!d.ended) fail("truncated: no end line");
    if ((*d.declared)[0] != vertex_count || (*d.declared)[1] != triangle_count) {
      fail(fmt::format("{} vertices and {} triangles where the header says {} and {}", vertex_count,
                       triangle_count, (*d.declared)[0], (*d.declared)[1]));
    }
  }
  for (std::size_t i = 0; i < d.corners.size(); ++i) {
    const Corner& c = d.corners[i];
    if (static_cast<std::uint64_t>(c.v) >= vertex_count) {
      fail(fmt::format("triangle {} uses vertex {} of {}", i / 3, c.v + 1, vertex_count));
    }
    if (c.n >= 0 && static_cast<std::uint64_t>(c.n) >= normal_count) {
      fail(fmt::format("triangle {} uses normal {} of {}", i / 3, c.n + 1, normal_count));
    }
  }
  if (vertex_count + d.corners.size() > 0xffffffffu) fail("too many vertices for 32-bit indices");
}

constexpr std::int64_t kUnused = -2;  // the normal of an OBJ vertex no face uses

// Mesh vertices: OBJ vertex v with the first normal it is used with keeps number v; another
// normal makes a copy, numbered after the OBJ vertices.
struct Welded {
  std::vector<std::uint32_t> indices;
  std::vector<std::int64_t> normal_of;    // of each OBJ vertex
  std::vector<std::uint32_t> source_of;   // the OBJ vertex of each copy
  std::vector<std::int64_t> copy_normal;  // the normal of each copy

  std::size_t source(std::size_t v) const {
    return v < normal_of.size() ? v : source_of[v - normal_of.size()];
  }
  std::size_t total() const { return normal_of.size() + source_of.size(); }
};

Welded weld(const std::vector<Corner>& corners, std::size_t vertex_count) {
  Welded out;
  out.normal_of.assign(vertex_count, kUnused);
  std::map<std::pair<std::int64_t, std::int64_t>, std::uint32_t> copies;
  out.indices.reserve(corners.size());
  for (const Corner& c : corners) {
    std::int64_t& n = out.normal_of[static_cast<std::size_t>(c.v)];
    if (n == kUnused) n = c.n;
    if (n == c.n) {
      out.indices.push_back(static_cast<std::uint32_t>(c.v));
      continue;
    }
    auto [it, fresh] = copies.emplace(
        std::pair{c.v, c.n}, static_cast<std::uint32_t>(vertex_count + out.source_of.size()));
    if (fresh) {
      out.source_of.push_back(static_cast<std::uint32_t>(c.v));
      out.copy_normal.push_back(c.n);
    }
    out.indices.push_back(it->second);
  }
  return out;
}

// Normals when every vertex has one; an unused vertex takes the normal of its number.
void weld_normals(const ObjData& d, const Welded& w, mesh::Mesh& m) {
  std::size_t vertex_count = w.normal_of.size();
  std::size_t normal_count = d.normals.size() / 3;
  std::size_t total = w.total();
  bool all_normals = normal_count > 0;
  std::vector<std::int64_t> normal_index(total);
  for (std::size_t v = 0; v < total && all_normals; ++v) {
    std::int64_t n = v < vertex_count ? w.normal_of[v] : w.copy_normal[v - vertex_count];
    if (n == kUnused) n = v < normal_count ? static_cast<std::int64_t>(v) : -1;
    normal_index[v] = n;
    if (n < 0) all_normals = false;
  }
  if (!all_normals) return;
  m.normals.resize(3 * total);
  for (std::size_t v = 0; v < total; ++v) {
    for (int i = 0; i < 3; ++i) {
      m.normals[3 * v + i] = d.normals[3 * static_cast<std::size_t>(normal_index[v]) + i];
    }
  }
}

// Colours, when the file has any: see the top of the file.
void weld_colors(const ObjData& d, const Welded& w, mesh::Mesh& m) {
  bool any_material_color = false;
  for (const Material* mat : d.used) any_material_color = any_material_color || mat->kd.has_value();
  if (!d.any_vertex_color && !any_material_color) return;
  std::size_t total = w.total();
  std::vector<const std::array<float, 3>*> first(total, nullptr), any(total, nullptr);
  for (std::size_t t = 0; t < d.triangle_material.size(); ++t) {
    int mat = d.triangle_material[t];
    if (mat < 0 || !d.used[static_cast<std::size_t>(mat)]->kd) continue;
    const std::array<float, 3>* kd = &*d.used[static_cast<std::size_t>(mat)]->kd;
    std::uint32_t a = m.indices[3 * t];
    if (first[a] == nullptr) first[a] = kd;
    for (int k = 1; k < 3; ++k) {
      std::uint32_t b = m.indices[3 * t + k];
      if (any[b] == nullptr) any[b] = kd;
    }
  }
  m.colors.resize(3 * total);
  for (std::size_t v = 0; v < total; ++v) {
    std::size_t s = w.source(v);
    const std::array<float, 3>* kd = first[v] != nullptr ? first[v] : any[v];
    for (int i = 0; i < 3; ++i) {
      float c = 1.0f;
      if (d.has_vertex_color[s]) {
        c = d.vertex_colors[3 * s + i];
      } else if (kd != nullptr) {
        c = (*kd)[i];
      }
      m.colors[3 * v + i] = c;
    }
  }
}

}  // namespace

mesh::Mesh decode_obj(std::string_view bytes, const std::string& path) {
  ObjData d = read_statements(bytes, path);
  check_complete(d);
  Welded w = weld(d.corners, d.positions.size() / 3);
  mesh::Mesh m;
  m.indices = std::move(w.indices);
  std::size_t total = w.total();
  m.positions.resize(3 * total);
  for (std::size_t v = 0; v < total; ++v) {
    for (int i = 0; i < 3; ++i) m.positions[3 * v + i] = d.positions[3 * w.source(v) + i];
  }
  weld_normals(d, w, m);
  weld_colors(d, w, m);
  return m;
}

}  // namespace lsys::exporter::detail
