// The PLY reader: ascii, binary_little_endian and binary_big_endian, properties of any type.
// x, y and z are taken by name from the first 'vertex' element; the elements before it are
// skipped row by row and those after it are not read. Messages read `path: header: what` and
// `path: point N: what`.
#include <cmath>
#include <cstdint>
#include <vector>

#include <fmt/format.h>

#include "lsys/core/ply.hpp"
#include "readers.hpp"

namespace lsys::core::io {
namespace {

using ply::Element;
using ply::Header;
using ply::Property;
using ply::Type;
using ply::size_of;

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

  // Reads row `r` of `e`, storing property i into xyz[slot[i]] when slot[i] is 0-2.
  void row(const Element& e, const std::vector<int>& slot, std::uint64_t r, double* xyz,
           const std::string& what) {
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      if (slot[i] >= 0) {  // never a list
        xyz[slot[i]] = value(p.type, r, e, what);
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
  std::vector<int> slot(v.properties.size(), -1);
  std::size_t row_size = 0;  // bytes of a binary row without its lists' items
  for (int axis = 0; axis < 3; ++axis) {
    const char* name = axis == 0 ? "x" : axis == 1 ? "y" : "z";
    std::size_t i = 0;
    while (i < v.properties.size() && (v.properties[i].list || v.properties[i].name != name)) ++i;
    if (i == v.properties.size()) {
      fail(fmt::format("{}: header: the vertex element has no '{}' property", path, name));
    }
    slot[i] = axis;
  }
  for (const Property& p : v.properties) row_size += size_of(p.list ? p.count_type : p.type);

  Body body(file, h);
  double ignored[3];
  for (std::size_t e = 0; e < vertex; ++e) {
    if (h.elements[e].properties.empty()) continue;  // rows of nothing
    const std::vector<int> none(h.elements[e].properties.size(), -1);
    const std::string what = fmt::format("element '{}' row", h.elements[e].name);
    for (std::uint64_t r = 0; r < h.elements[e].count; ++r) {
      body.row(h.elements[e], none, r, ignored, what);
    }
  }
  // Room for the points, or for as many as the bytes left could hold when the count lies.
  const std::uint64_t fit = (file.bytes().size() - h.body) / (h.encoding == ply::Encoding::Ascii ? 6 : row_size) + 1;
  sink.reserve(static_cast<std::size_t>(std::min(v.count, fit)));
  const std::string point = "point";
  for (std::uint64_t r = 0; r < v.count; ++r) {
    double xyz[3];
    body.row(v, slot, r, xyz, point);
    if (const char* why = sink.add({xyz[0], xyz[1], xyz[2]}))
      fail(fmt::format("{}: point {}: {}", path, r + 1, why));
  }
  if (vertex + 1 == h.elements.size() && body.more(row_size)) {
    fail(fmt::format("{}: point {}: the file holds more than the {} points the header announces",
                     path, v.count + 1, v.count));
  }
}

}  // namespace lsys::core::io
