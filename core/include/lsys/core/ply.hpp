// The PLY header (ascii, binary_little_endian and binary_big_endian 1.0) and binary values,
// shared by the two PLY readers: meshes (runtime/export) and clouds (core's read_cloud). Each
// reader reads its own elements from Header::body on.
#pragma once

#include <bit>
#include <charconv>
#include <cstdint>
#include <cstring>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace lsys::core::ply {

enum class Type : std::uint8_t { I8, U8, I16, U16, I32, U32, F32, F64 };
enum class Encoding : std::uint8_t { Ascii, BinaryLittle, BinaryBig };

inline std::optional<Type> type_named(std::string_view n) {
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

inline std::size_t size_of(Type t) {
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
  Type count_type = Type::U8;  // of a list
  Type type = Type::F32;       // of the value, or of a list's items
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::vector<Property> properties;
};

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
  std::size_t body = 0;  // offset of the first byte after 'end_header'
};

// A malformed header: `line` is the header line at fault (from 1), or 0 when the header as a
// whole is (no 'ply' line, no 'format' line, no 'end_header').
struct HeaderError : std::runtime_error {
  HeaderError(std::size_t at, const std::string& what) : std::runtime_error(what), line(at) {}
  std::size_t line;
};

namespace detail {

inline std::vector<std::string_view> words(std::string_view line) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < line.size()) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < line.size() && line[i] != ' ' && line[i] != '\t') ++i;
    if (i > start) out.push_back(line.substr(start, i - start));
  }
  return out;
}

inline Property property(const std::vector<std::string_view>& w, std::size_t number) {
  auto bad = [&](const std::string& what) { throw HeaderError(number, what); };
  Property p;
  if (w.size() == 5 && w[1] == "list") {
    const auto count_type = type_named(w[2]), type = type_named(w[3]);
    if (!count_type || !type)
      bad("unknown list type '" + std::string(w[2]) + " " + std::string(w[3]) + "'");
    if (*count_type == Type::F32 || *count_type == Type::F64) bad("a list counted by floats");
    p.list = true;
    p.count_type = *count_type;
    p.type = *type;
    p.name = std::string(w[4]);
  } else if (w.size() == 3) {
    const auto type = type_named(w[1]);
    if (!type) bad("unknown property type '" + std::string(w[1]) + "'");
    p.type = *type;
    p.name = std::string(w[2]);
  } else {
    bad("expected 'property <type> <name>' or 'property list <type> <type> <name>'");
  }
  return p;
}

}  // namespace detail

// Reads the header at the start of `bytes`. Throws HeaderError.
inline Header parse_header(std::string_view bytes) {
  Header h;
  std::size_t pos = 0;
  bool saw_format = false;
  for (std::size_t number = 1;; ++number) {
    const std::size_t end = bytes.find('\n', pos);
    if (end == std::string_view::npos) {
      if (number == 1 && !bytes.starts_with("ply"))
        throw HeaderError(0, "not a PLY file (no 'ply' line)");
      throw HeaderError(0, "the file ends before 'end_header'");
    }
    std::string_view line = bytes.substr(pos, end - pos);
    pos = end + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    auto bad = [&](const std::string& what) { throw HeaderError(number, what); };
    if (number == 1) {
      if (line != "ply") throw HeaderError(0, "not a PLY file (the first line is not 'ply')");
      continue;
    }
    const std::vector<std::string_view> w = detail::words(line);
    if (w.empty() || w[0] == "comment" || w[0] == "obj_info") continue;
    if (w[0] == "end_header") break;
    if (w[0] == "format") {
      if (w.size() != 3 || w[2] != "1.0") bad("expected 'format <encoding> 1.0'");
      if (w[1] == "ascii") {
        h.encoding = Encoding::Ascii;
      } else if (w[1] == "binary_little_endian") {
        h.encoding = Encoding::BinaryLittle;
      } else if (w[1] == "binary_big_endian") {
        h.encoding = Encoding::BinaryBig;
      } else {
        bad("unknown format '" + std::string(w[1]) + "'");
      }
      saw_format = true;
    } else if (w[0] == "element") {
      if (w.size() != 3) bad("expected 'element <name> <count>'");
      Element e;
      e.name = std::string(w[1]);
      const auto [p, ec] = std::from_chars(w[2].data(), w[2].data() + w[2].size(), e.count);
      if (ec != std::errc() || p != w[2].data() + w[2].size())
        bad("bad element count '" + std::string(w[2]) + "'");
      h.elements.push_back(std::move(e));
    } else if (w[0] == "property") {
      if (h.elements.empty()) bad("a property before any element");
      h.elements.back().properties.push_back(detail::property(w, number));
    } else {
      bad("unknown keyword '" + std::string(w[0]) + "'");
    }
  }
  if (!saw_format) throw HeaderError(0, "no 'format' line");
  h.body = pos;
  return h;
}

// The binary value of type t at p (size_of(t) bytes), byte-swapped when `swap`.
inline double load(const void* p, Type t, bool swap) {
  auto get = [&]<typename U>(U) {
    U u;
    std::memcpy(&u, p, sizeof u);
    if (!swap) return u;
    if constexpr (sizeof u == 1) return u;
    if constexpr (sizeof u == 2) return static_cast<U>(__builtin_bswap16(u));
    if constexpr (sizeof u == 4) return static_cast<U>(__builtin_bswap32(u));
    if constexpr (sizeof u == 8) return static_cast<U>(__builtin_bswap64(u));
  };
  switch (t) {
    case Type::I8: return static_cast<std::int8_t>(get(std::uint8_t{}));
    case Type::U8: return get(std::uint8_t{});
    case Type::I16: return static_cast<std::int16_t>(get(std::uint16_t{}));
    case Type::U16: return get(std::uint16_t{});
    case Type::I32: return static_cast<std::int32_t>(get(std::uint32_t{}));
    case Type::U32: return get(std::uint32_t{});
    case Type::F32: return std::bit_cast<float>(get(std::uint32_t{}));
    case Type::F64: return std::bit_cast<double>(get(std::uint64_t{}));
  }
  return 0;
}

// Whether binary values of `e` must be byte-swapped on this machine.
inline bool swapped(Encoding e) {
  return (e == Encoding::BinaryBig) != (std::endian::native == std::endian::big);
}

}  // namespace lsys::core::ply
