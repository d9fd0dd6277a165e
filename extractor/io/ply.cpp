// The PLY reader: ascii, binary_little_endian and binary_big_endian, properties of any type.
// x, y and z are taken by name from the first 'vertex' element; the elements before it are
// skipped row by row and those after it are not read. Messages read `path: header: what` and
// `path: point N: what`.
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "readers.hpp"

namespace lsys::extract::io {
namespace {

enum class Type : std::uint8_t { I8, U8, I16, U16, I32, U32, F32, F64 };

std::optional<Type> type_named(std::string_view n) {
  if (n == "char" || n == "int8") return Type::I8;
  if (n == "uchar" || n == "uint8") return Type::U8;
  if (n == "short" || n == "int16") return Type::I16;
  if (n == "ushort" || n == "uint16") return Type::U16;
  if (n == "int" || n == "int32") return Type::I32;
  if (n == "uint" || n == "uint32") return Type::U32;
  if (n == "float" || n == "float32") return Type::F32;
  if (n == "double" || n == "float64") return Type::F64;
  return std::nullopt;
}

std::size_t size_of(Type t) {
  switch (t) {
    case Type::I8:
    case Type::U8: return 1;
    case Type::I16:
    case Type::U16: return 2;
    case Type::I32:
    case Type::U32:
    case Type::F32: return 4;
    case Type::F64: return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  bool list = false;
  Type count_type = Type::U8;
  Type type = Type::F32;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  bool ascii = true;
  bool big = false;
  std::vector<Element> elements;
  std::size_t body = 0;  // offset of the first byte after the header
};

std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

Header parse_header(std::string_view bytes, const std::string& path) {
  auto bad = [&](const std::string& what) { fail(fmt::format("{}: header: {}", path, what)); };
  Header h;
  std::size_t pos = 0;
  bool saw_format = false;
  for (std::size_t number = 1;; ++number) {
    std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) {
      if (number == 1 && !bytes.starts_with("ply")) bad("not a PLY file (no 'ply' line)");
      bad("the file ends before 'end_header'");
    }
    std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    auto bad_line = [&](const std::string& what) { bad(fmt::format("line {}: {}", number, what)); };
    if (number == 1) {
      if (line != "ply") bad("not a PLY file (the first line is not 'ply')");
      continue;
    }
    std::vector<std::string_view> w = words(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") bad_line("expected 'format <encoding> 1.0'");
      if (w[1] == "binary_little_endian" || w[1] == "binary_big_endian") {
        h.ascii = false;
        h.big = w[1] == "binary_big_endian";
      } else if (w[1] != "ascii") {
        bad_line(fmt::format("unknown format '{}'", w[1]));
      }
      saw_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) bad_line("expected 'element <name> <count>'");
      Element e;
      e.name = std::string(w[1]);
      auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (ec != std::errc() || p != w[2].data() + w[2].size()) {
        bad_line(fmt::format("bad element count '{}'", w[2]));
      }
      h.elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (h.elements.empty()) bad_line("a property before any element");
      Property prop;
      if (w.size() == 5 && w[1] == "list") {
        auto count_type = type_named(w[2]);
        auto type = type_named(w[3]);
        if (!count_type || !type) bad_line(fmt::format("unknown list type '{} {}'", w[2], w[3]));
        if (*count_type == Type::F32 || *count_type == Type::F64)
          bad_line("a list counted by floats");
        prop.list = true;
        prop.count_type = *count_type;
        prop.type = *type;
        prop.name = std::string(w[4]);
      } else if (w.size() == 3) {
        auto type = type_named(w[1]);
        if (!type) bad_line(fmt::format("unknown property type '{}'", w[1]));
        prop.type = *type;
        prop.name = std::string(w[2]);
      } else {
        bad_line("expected 'property <type> <name>' or 'property list <type> <type> <name>'");
      }
      h.elements.back().properties.push_back(std::move(prop));
    } else {
      bad_line(fmt::format("unknown keyword '{}'", w[0]));
    }
  }
  if (!saw_format) bad("no 'format' line");
  h.body = pos;
  return h;
}

// The values of a binary body, one at a time.
class Binary {
 public:
  Binary(MappedFile& file, std::size_t start, bool big)
      : file_(file),
        data_(reinterpret_cast<const unsigned char*>(file.bytes().data())),
        pos_(start),
        size_(file.bytes().size()),
        swap_(big != (std::endian::native == std::endian::big)) {}

  std::size_t left() const { return size_ - pos_; }
  void skip(std::size_t n) { pos_ += n; }
  void passed() { file_.passed(pos_); }

  // The next value, which the caller has checked fits in what is left.
  double next(Type t) {
    const unsigned char* b = data_ + pos_;
    pos_ += size_of(t);
    switch (t) {
      case Type::I8: return static_cast<std::int8_t>(b[0]);
      case Type::U8: return b[0];
      case Type::I16: return static_cast<std::int16_t>(load<std::uint16_t>(b));
      case Type::U16: return load<std::uint16_t>(b);
      case Type::I32: return static_cast<std::int32_t>(load<std::uint32_t>(b));
      case Type::U32: return load<std::uint32_t>(b);
      case Type::F32: return std::bit_cast<float>(load<std::uint32_t>(b));
      case Type::F64: return std::bit_cast<double>(load<std::uint64_t>(b));
    }
    return 0;
  }

 private:
  template <typename U>
  U load(const unsigned char* b) const {
    U u;
    std::memcpy(&u, b, sizeof u);
    if (!swap_) return u;
    if constexpr (sizeof u == 2) return __builtin_bswap16(u);
    if constexpr (sizeof u == 4) return __builtin_bswap32(u);
    if constexpr (sizeof u == 8) return __builtin_bswap64(u);
  }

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
      : path_(file.path()), ascii_(h.ascii), binary_(file, h.body, h.big), text_(file, h.body) {}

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
  const std::uint64_t fit = (file.bytes().size() - h.body) / (h.ascii ? 6 : row_size) + 1;
  sink.reserve(static_cast<std::size_t>(std::min(v.count, fit)));
  const std::string point = "point";
  for (std::uint64_t r = 0; r < v.count; ++r) {
    double xyz[3];
    body.row(v, slot, r, xyz, point);
    if (!sink.add({xyz[0], xyz[1], xyz[2]})) {
      fail(fmt::format("{}: point {}: coordinate is not finite", path, r + 1));
    }
  }
  if (vertex + 1 == h.elements.size() && body.more(row_size)) {
    fail(fmt::format("{}: point {}: the file holds more than the {} points the header announces",
                     path, v.count + 1, v.count));
  }
}

}  // namespace lsys::extract::io
