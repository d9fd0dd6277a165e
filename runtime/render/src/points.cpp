// Point cloud files: text (.xyz, .txt, .asc) and PLY (ascii, binary little or big endian).
//
// Text: one point a line, x y z [r g b ...] separated by blanks or commas. Blank lines and
// lines starting with '#' are skipped anywhere; other lines that are not at least three
// numbers are skipped only before the first point (a header) and are errors after it. The
// first point decides whether the file has colours (six or more numbers); colours above 1
// anywhere mean the file uses 0..255.
//
// PLY: the element "vertex" with properties x, y, z of any scalar type and optionally red,
// green, blue (integers scaled by their type's maximum, floats taken as 0..1); other
// elements and properties, lists included, are skipped.
#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "lsys/core/ply.hpp"
#include "lsys/render/render.hpp"

namespace lsys::render {
namespace {

std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw RenderError(fmt::format("cannot read '{}'", path));
  std::string data((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad()) throw RenderError(fmt::format("cannot read '{}'", path));
  return data;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

bool is_blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// Splits on blanks (and commas when `commas`), skipping empty fields.
void split(std::string_view line, bool commas, std::vector<std::string_view>& out) {
  out.clear();
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (is_blank(line[i]) || (commas && line[i] == ','))) ++i;
    std::size_t j = i;
    while (j < line.size() && !is_blank(line[j]) && !(commas && line[j] == ',')) ++j;
    if (j > i) out.push_back(line.substr(i, j - i));
    i = j;
  }
}

// A whole field as a number; out-of-range values become infinities (and are then rejected
// as non-finite rather than skipped).
bool parse_number(std::string_view s, double& v) {
  if (!s.empty() && s[0] == '+') s.remove_prefix(1);
  auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (end != s.data() + s.size() || s.empty()) return false;
  if (ec == std::errc::result_out_of_range) {
    v = s[0] == '-' ? -std::numeric_limits<double>::infinity()
                    : std::numeric_limits<double>::infinity();
    // A tiny value underflows, which is not an error.
    std::string_view digits = s[0] == '-' ? s.substr(1) : s;
    auto epos = digits.find_first_of("eE");
    if (epos != std::string_view::npos && epos + 1 < digits.size() && digits[epos + 1] == '-')
      v = 0;
    return true;
  }
  return ec == std::errc();
}

void scale_colors(std::vector<float>& rgb) {
  float top = 0;
  for (float c : rgb) top = std::max(top, c);
  if (top > 1)
    for (float& c : rgb) c /= 255.0f;
  for (float& c : rgb) c = std::clamp(c, 0.0f, 1.0f);
}

// The line that starts at `pos`, without its '\n'; `pos` moves past it.
std::string_view take_line(const std::string& data, std::size_t& pos) {
  std::size_t end = data.find('\n', pos);
  if (end == std::string::npos) end = data.size();
  std::string_view line(data.data() + pos, end - pos);
  pos = end + 1;
  return line;
}

void read_text(const std::string& path, const std::string& data, std::vector<float>& xyz,
               std::vector<float>& rgb) {
  std::vector<std::string_view> fields;
  bool started = false, colored = false;
  std::size_t line_no = 0, pos = 0;
  double v[6] = {0, 0, 0, 0, 0, 0};
  while (pos < data.size()) {
    ++line_no;
    split(take_line(data, pos), true, fields);
    if (fields.empty() || fields[0][0] == '#') continue;
    bool numbers = fields.size() >= 3;
    std::size_t wanted = std::min<std::size_t>(fields.size(), 6);
    for (std::size_t i = 0; numbers && i < fields.size(); ++i) {
      double x = 0;
      numbers = parse_number(fields[i], x);
      if (i < wanted) v[i] = x;
    }
    if (!numbers) {
      if (!started) continue;  // header
      throw RenderError(fmt::format("{}:{}: expected x y z [r g b]", path, line_no));
    }
    if (!started) {
      started = true;
      colored = fields.size() >= 6;
    } else if (colored && fields.size() < 6) {
      throw RenderError(
          fmt::format("{}:{}: expected x y z r g b like the lines before", path, line_no));
    }
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(v[k]))
        throw RenderError(fmt::format("{}:{}: non-finite coordinate", path, line_no));
      xyz.push_back(static_cast<float>(v[k]));
      if (!std::isfinite(xyz.back()))
        throw RenderError(fmt::format("{}:{}: coordinate out of range", path, line_no));
    }
    if (colored) {
      for (int k = 3; k < 6; ++k) {
        if (!std::isfinite(v[k]))
          throw RenderError(fmt::format("{}:{}: non-finite colour", path, line_no));
        rgb.push_back(static_cast<float>(v[k]));
      }
    }
  }
  scale_colors(rgb);
}

// ---- PLY ----

using core::ply::Element;
using core::ply::Encoding;
using core::ply::Property;
using core::ply::Type;
using core::ply::size_of;

// The colour scale of a type: 1 for floats, the maximum for unsigned integers.
double color_scale(Type t) {
  switch (t) {
    case Type::I8: return 127.0;
    case Type::U8: return 255.0;
    case Type::I16: return 32767.0;
    case Type::U16: return 65535.0;
    case Type::I32: return 2147483647.0;
    case Type::U32: return 4294967295.0;
    case Type::F32:
    case Type::F64: return 1.0;
  }
  return 1.0;
}

// Where the vertex properties we use sit among an element's properties (-1: absent).
struct Layout {
  int x = -1, y = -1, z = -1, r = -1, g = -1, b = -1;
};

Layout layout_of(const Element& e, const std::string& path) {
  Layout l;
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    const Property& p = e.properties[i];
    int* slot = nullptr;
    if (p.name == "x") slot = &l.x;
    if (p.name == "y") slot = &l.y;
    if (p.name == "z") slot = &l.z;
    if (p.name == "red" || p.name == "r" || p.name == "diffuse_red") slot = &l.r;
    if (p.name == "green" || p.name == "g" || p.name == "diffuse_green") slot = &l.g;
    if (p.name == "blue" || p.name == "b" || p.name == "diffuse_blue") slot = &l.b;
    if (!slot) continue;
    if (p.list) throw RenderError(fmt::format("{}: vertex property '{}' is a list", path, p.name));
    if (*slot < 0) *slot = static_cast<int>(i);
  }
  if (l.x < 0 || l.y < 0 || l.z < 0)
    throw RenderError(fmt::format("{}: the vertex element lacks x, y or z", path));
  if (l.r < 0 || l.g < 0 || l.b < 0) l.r = l.g = l.b = -1;
  return l;
}

void add_vertex(const std::string& path, std::uint64_t index, const std::vector<double>& values,
                const Element& e, const Layout& l, std::vector<float>& xyz,
                std::vector<float>& rgb) {
  for (int k : {l.x, l.y, l.z}) {
    double v = values[k];
    float f = static_cast<float>(v);
    if (!std::isfinite(v) || !std::isfinite(f))
      throw RenderError(fmt::format("{}: vertex {} has a non-finite coordinate", path, index));
    xyz.push_back(f);
  }
  if (l.r >= 0) {
    for (int k : {l.r, l.g, l.b}) {
      double v = values[k] / color_scale(e.properties[k].type);
      if (!std::isfinite(v))
        throw RenderError(fmt::format("{}: vertex {} has a non-finite colour", path, index));
      rgb.push_back(static_cast<float>(std::clamp(v, 0.0, 1.0)));
    }
  }
}

void read_ply(const std::string& path, const std::string& data, std::vector<float>& xyz,
              std::vector<float>& rgb) {
  core::ply::Header header;
  try {
    header = core::ply::parse_header(data);
  } catch (const core::ply::HeaderError& e) {
    if (e.line == 0) throw RenderError(fmt::format("{}: {}", path, e.what()));
    throw RenderError(fmt::format("{}:{}: {}", path, e.line, e.what()));
  }
  const std::vector<Element>& elements = header.elements;
  std::size_t pos = header.body;
  std::size_t line_no = static_cast<std::size_t>(
      std::count(data.begin(), data.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
  std::vector<double> values;
  if (header.encoding == Encoding::Ascii) {
    std::vector<std::string_view> fields;
    auto next_line = [&]() -> bool {
      while (pos < data.size()) {
        ++line_no;
        split(take_line(data, pos), false, fields);
        if (!fields.empty()) return true;
      }
      return false;
    };
    for (const Element& e : elements) {
      const bool vertex = e.name == "vertex";
      Layout l;
      if (vertex) {
        l = layout_of(e, path);
        xyz.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(e.count, data.size() / 6)) *
                    3);
      }
      for (std::uint64_t i = 0; i < e.count; ++i) {
        if (!next_line())
          throw RenderError(fmt::format("{}: the file ends inside element '{}' ({} of {})", path,
                                        e.name, i, e.count));
        if (!vertex) continue;  // one element a line
        values.assign(e.properties.size(), 0.0);
        std::size_t k = 0;
        for (std::size_t p = 0; p < e.properties.size(); ++p) {
          double v = 0;
          auto bad_field = [&]() {
            return RenderError(fmt::format("{}:{}: vertex {}: bad value for '{}'", path, line_no, i,
                                           e.properties[p].name));
          };
          if (k >= fields.size() || !parse_number(fields[k++], v)) throw bad_field();
          if (e.properties[p].list) {  // skip the list's items
            if (!(v >= 0) || v > static_cast<double>(fields.size())) throw bad_field();
            k += static_cast<std::size_t>(v);
            if (k > fields.size()) throw bad_field();
          }
          values[p] = v;
        }
        if (std::isnan(values[l.x]) || std::isnan(values[l.y]) || std::isnan(values[l.z]) ||
            std::isinf(values[l.x]) || std::isinf(values[l.y]) || std::isinf(values[l.z]))
          throw RenderError(
              fmt::format("{}:{}: vertex {} has a non-finite coordinate", path, line_no, i));
        add_vertex(path, i, values, e, l, xyz, rgb);
      }
    }
    return;
  }

  const bool swap = core::ply::swapped(header.encoding);
  for (const Element& e : elements) {
    const bool vertex = e.name == "vertex";
    Layout l;
    if (vertex) l = layout_of(e, path);
    bool fixed = std::none_of(e.properties.begin(), e.properties.end(),
                              [](const Property& p) { return p.list; });
    std::size_t record = 0;
    for (const Property& p : e.properties) record += size_of(p.type);
    if (fixed && record > 0 && e.count > (data.size() - pos) / record)
      throw RenderError(fmt::format("{}: the file ends inside element '{}'", path, e.name));
    if (vertex)  // at least one byte a vertex
      xyz.reserve(static_cast<std::size_t>(std::min<std::uint64_t>(e.count, data.size() - pos)) *
                  3);
    if (fixed && !vertex) {
      pos += static_cast<std::size_t>(e.count) * record;
      continue;
    }
    values.assign(e.properties.size(), 0.0);
    for (std::uint64_t i = 0; i < e.count; ++i) {
      for (std::size_t p = 0; p < e.properties.size(); ++p) {
        const Property& prop = e.properties[p];
        auto need = [&](std::size_t n) {
          if (data.size() - pos < n)
            throw RenderError(fmt::format("{}: the file ends inside element '{}' ({} of {})", path,
                                          e.name, i, e.count));
        };
        if (prop.list) {
          need(size_of(prop.count_type));
          double n = core::ply::load(data.data() + pos, prop.count_type, swap);
          pos += size_of(prop.count_type);
          if (n < 0) throw RenderError(fmt::format("{}: negative list length", path));
          std::size_t bytes = static_cast<std::size_t>(n) * size_of(prop.type);
          need(bytes);
          pos += bytes;
          values[p] = n;
        } else {
          need(size_of(prop.type));
          values[p] = core::ply::load(data.data() + pos, prop.type, swap);
          pos += size_of(prop.type);
        }
      }
      if (vertex) add_vertex(path, i, values, e, l, xyz, rgb);
    }
  }
}

}  // namespace

void read_points(const std::string& path, std::vector<float>& xyz, std::vector<float>& rgb) {
  xyz.clear();
  rgb.clear();
  std::string ext = lower(std::filesystem::path(path).extension().string());
  if (!ext.empty()) ext.erase(0, 1);
  if (ext != "ply" && ext != "xyz" && ext != "txt" && ext != "asc")
    throw RenderError(
        fmt::format("'{}': unknown point cloud format (expected .ply, .xyz, .txt or .asc)", path));
  std::string data = read_file(path);
  if (ext == "ply") {
    read_ply(path, data, xyz, rgb);
  } else {
    read_text(path, data, xyz, rgb);
  }
}

}  // namespace lsys::render
