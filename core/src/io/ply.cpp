// The PLY reader: ascii, binary_little_endian and binary_big_endian, properties of any type.
// x, y and z (and red, green and blue, intensity, returns and classification: see PointCloud)
// are taken by name from the first
// 'vertex' element; the elements before it are skipped row by row and those after it are not
// read. Messages read `path: header: what` and
// `path: point N: what`.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <optional>
#include <string_view>
#include <vector>

#include <fmt/format.h>

#include "lsys/core/ply.hpp"
#include "readers.hpp"

namespace lsys::core::io {
namespace {

using ply::Element;
using ply::Header;
using ply::Property;
using ply::size_of;
using ply::Type;

Header parse_header(std::string_view bytes, const std::string& path) {
  try {
    return ply::parse_header(bytes);
  } catch (const ply::HeaderError& e) {
    if (e.line == 0) fail(fmt::format("{}: header: {}", path, e.what()));
    fail(fmt::format("{}: header: line {}: {}", path, e.line, e.what()));
  }
}

// The values of a binary body, one at a time.
class Binary {
 public:
  Binary(MappedFile& file, std::size_t start, ply::Encoding encoding)
      : file_(file),
        data_(reinterpret_cast<const unsigned char*>(file.bytes().data())),
        pos_(start),
        size_(file.bytes().size()),
        swap_(ply::swapped(encoding)) {}

  std::size_t left() const { return size_ - pos_; }
  void skip(std::size_t n) { pos_ += n; }
  void passed() { file_.passed(pos_); }

  // The next value, which the caller has checked fits in what is left.
  double next(Type t) {
    const double v = ply::load(data_ + pos_, t, swap_);
    pos_ += size_of(t);
    return v;
  }

 private:
  MappedFile& file_;
  const unsigned char* data_;
  std::size_t pos_;
  std::size_t size_;
  bool swap_;
};

// The words of an ascii body, one at a time.
class Ascii {
 public:
  Ascii(MappedFile& file, std::size_t start) : file_(file), text_(file.bytes()), pos_(start) {}

  bool next(std::string_view& word) {
    while (pos_ < text_.size() && is_space(text_[pos_])) ++pos_;
    std::size_t start = pos_;
    while (pos_ < text_.size() && !is_space(text_[pos_])) ++pos_;
    word = text_.substr(start, pos_ - start);
    return pos_ > start;
  }
  void passed() { file_.passed(pos_); }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

  MappedFile& file_;
  std::string_view text_;
  std::size_t pos_;
};

// The rows of the body, in either encoding; messages name a row as `what` and its number.
class Body {
 public:
  Body(MappedFile& file, const Header& h)
      : path_(file.path()),
        ascii_(h.encoding == ply::Encoding::Ascii),
        binary_(file, h.body, h.encoding),
        text_(file, h.body) {}

  // Reads row `r` of `e`, storing property i into values[slot[i]] when slot[i] is not -1.
  void row(const Element& e, const std::vector<int>& slot, std::uint64_t r, double* values,
           const std::string& what) {
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      if (slot[i] >= 0) {  // never a list
        values[slot[i]] = value(p.type, r, e, what);
        continue;
      }
      std::uint64_t items = 1;
      if (p.list) {
        double n = value(p.count_type, r, e, what);
        if (!(n >= 0) || n != std::floor(n)) {
          fail(fmt::format("{}: {} {}: bad list length {}", path_, what, r + 1, n));
        }
        items = static_cast<std::uint64_t>(n);
      }
      if (ascii_) {
        std::string_view word;
        for (std::uint64_t k = 0; k < items; ++k) {
          if (!text_.next(word)) ends(r, e, what);
        }
      } else {
        if (items > binary_.left() / size_of(p.type)) ends(r, e, what);
        binary_.skip(items * size_of(p.type));
      }
    }
    if (ascii_) {
      text_.passed();
    } else {
      binary_.passed();
    }
  }

  // Whether anything but blanks (ascii) or less than `row` bytes (binary) is left.
  bool more(std::size_t row) {
    std::string_view word;
    return ascii_ ? text_.next(word) : binary_.left() >= row && row > 0;
  }

 private:
  double value(Type t, std::uint64_t r, const Element& e, const std::string& what) {
    if (!ascii_) {
      if (binary_.left() < size_of(t)) ends(r, e, what);
      return binary_.next(t);
    }
    std::string_view word;
    if (!text_.next(word)) ends(r, e, what);
    double v = 0;
    const char* end = parse_number(word.data(), word.data() + word.size(), v);
    if (end != word.data() + word.size()) {
      fail(fmt::format("{}: {} {}: '{}' is not a number", path_, what, r + 1, word));
    }
    return v;
  }

  [[noreturn]] void ends(std::uint64_t r, const Element& e, const std::string& what) const {
    fail(fmt::format("{}: {} {}: the file ends at {} {} of {}", path_, what, r + 1, what, r + 1,
                     e.count));
  }

  const std::string& path_;
  bool ascii_;
  Binary binary_;
  Ascii text_;
};

// Where a vertex row's values go: property i into slot[i], 0-2 for x y z, 3-5 for red green
// blue (which are left out unless all three are there), 6 intensity, 7 return_number, 8
// number_of_returns, 9 classification; -1 for the others.
struct Slots {
  static constexpr int kValues = 10, kIntensity = 6, kAttributes = 4;
  std::vector<int> slot;
  std::array<Type, 3> colour_type{};
  bool coloured = false;
  Type intensity_type{};
  std::array<bool, kAttributes> has{};  // intensity, return_number, ...
};

// The first property of `v` that is no list and has one of `names`, or none.
std::optional<std::size_t> find(const Element& v, std::initializer_list<std::string_view> names) {
  for (std::size_t i = 0; i < v.properties.size(); ++i) {
    const Property& p = v.properties[i];
    if (!p.list && std::find(names.begin(), names.end(), p.name) != names.end()) return i;
  }
  return std::nullopt;
}

Slots slots_of(const Element& v, const std::string& path) {
  Slots s;
  s.slot.assign(v.properties.size(), -1);
  for (int axis = 0; axis < 3; ++axis) {
    const std::string_view name = axis == 0 ? "x" : axis == 1 ? "y" : "z";
    const std::optional<std::size_t> i = find(v, {name});
    if (!i) fail(fmt::format("{}: header: the vertex element has no '{}' property", path, name));
    s.slot[*i] = axis;
  }
  const std::optional<std::size_t> colour[3] = {find(v, {"red", "r", "diffuse_red"}),
                                                find(v, {"green", "g", "diffuse_green"}),
                                                find(v, {"blue", "b", "diffuse_blue"})};
  s.coloured = colour[0] && colour[1] && colour[2];
  for (int c = 0; c < 3 && s.coloured; ++c) {
    s.slot[*colour[c]] = 3 + c;
    s.colour_type[c] = v.properties[*colour[c]].type;
  }
  const std::optional<std::size_t> attribute[Slots::kAttributes] = {
      find(v, {"intensity", "scalar_intensity"}), find(v, {"return_number"}),
      find(v, {"number_of_returns"}), find(v, {"classification"})};
  for (int a = 0; a < Slots::kAttributes; ++a) {
    if (!attribute[a]) continue;
    s.has[a] = true;
    s.slot[*attribute[a]] = Slots::kIntensity + a;
  }
  if (attribute[0]) s.intensity_type = v.properties[*attribute[0]].type;
  return s;
}

// The full scale of a colour or intensity of type t: the largest value of an integer type, 1 for
// floats.
double full_scale(Type t) {
  switch (t) {
    case Type::I8: return std::numeric_limits<std::int8_t>::max();
    case Type::U8: return std::numeric_limits<std::uint8_t>::max();
    case Type::I16: return std::numeric_limits<std::int16_t>::max();
    case Type::U16: return std::numeric_limits<std::uint16_t>::max();
    case Type::I32: return std::numeric_limits<std::int32_t>::max();
    case Type::U32: return std::numeric_limits<std::uint32_t>::max();
    case Type::F32:
    case Type::F64: break;
  }
  return 1;
}

// The colour of a vertex row's values, false when one of them is not finite.
bool colour_of(const Slots& s, const double* values, Sink::Rgb& rgb) {
  for (int c = 0; c < 3; ++c) {
    const double v = values[3 + c] / full_scale(s.colour_type[c]);
    if (!std::isfinite(v)) return false;
    rgb[c] = static_cast<float>(std::clamp(v, 0.0, 1.0));
  }
  return true;
}

// The attributes of a vertex row's values: those it has, finite; a byte's out of 0..255 left
// out.
Sink::Attributes attributes_of(const Slots& s, const double* values) {
  Sink::Attributes a;
  if (s.has[0]) {
    const double intensity = values[Slots::kIntensity] / full_scale(s.intensity_type);
    if (std::isfinite(intensity)) a.intensity = static_cast<float>(std::clamp(intensity, 0.0, 1.0));
  }
  int* const bytes[3] = {&a.return_number, &a.return_count, &a.classification};
  for (int k = 0; k < 3; ++k) {
    const double v = values[Slots::kIntensity + 1 + k];
    if (s.has[1 + k] && v >= 0 && v <= 255) *bytes[k] = static_cast<int>(v);
  }
  return a;
}

}  // namespace

void read_ply(MappedFile& file, Sink& sink) {
  const std::string& path = file.path();
  const Header h = parse_header(file.bytes(), path);
  std::size_t vertex = h.elements.size();
  for (std::size_t i = 0; i < h.elements.size() && vertex == h.elements.size(); ++i) {
    if (h.elements[i].name == "vertex") vertex = i;
  }
  if (vertex == h.elements.size()) fail(fmt::format("{}: header: no vertex element", path));
  const Element& v = h.elements[vertex];
  const Slots slots = slots_of(v, path);
  std::size_t row_size = 0;  // bytes of a binary row without its lists' items
  for (const Property& p : v.properties) row_size += size_of(p.list ? p.count_type : p.type);

  Body body(file, h);
  double ignored[Slots::kValues];
  for (std::size_t e = 0; e < vertex; ++e) {
    if (h.elements[e].properties.empty()) continue;  // rows of nothing
    const std::vector<int> none(h.elements[e].properties.size(), -1);
    const std::string what = fmt::format("element '{}' row", h.elements[e].name);
    for (std::uint64_t r = 0; r < h.elements[e].count; ++r) {
      body.row(h.elements[e], none, r, ignored, what);
    }
  }
  // Room for the points, or for as many as the bytes left could hold when the count lies.
  const std::size_t least_row = h.encoding == ply::Encoding::Ascii ? 6 : row_size;  // "0 0 0\n"
  const std::uint64_t fit = (file.bytes().size() - h.body) / least_row + 1;
  sink.reserve(static_cast<std::size_t>(std::min(v.count, fit)));
  const std::string point = "point";
  for (std::uint64_t r = 0; r < v.count; ++r) {
    double values[Slots::kValues];
    body.row(v, slots.slot, r, values, point);
    Sink::Rgb rgb;
    const bool has_rgb = slots.coloured && colour_of(slots, values, rgb);
    if (const char* why = sink.add({values[0], values[1], values[2]}, has_rgb ? &rgb : nullptr,
                                   attributes_of(slots, values)))
      fail(fmt::format("{}: point {}: {}", path, r + 1, why));
  }
  if (vertex + 1 == h.elements.size() && body.more(row_size)) {
    fail(fmt::format("{}: point {}: the file holds more than the {} points the header announces",
                     path, v.count + 1, v.count));
  }
}

}  // namespace lsys::core::io
