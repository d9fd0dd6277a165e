// The bit-pack codec (ASTM E2807, 9): a bytestream a field, each carried in pieces by the data
// packets of the section. An Integer or ScaledInteger takes ceil(log2(max - min + 1)) bits a
// value, least significant first, packed without gaps across bytes and packets; a Float takes
// 4 or 8 little-endian bytes; a String a length (one byte holding 2 × length for up to 127, or
// eight holding 2 × length + 1) and its bytes. Index and empty packets are passed over.
#include "e57_points.hpp"

#include <algorithm>
#include <bit>
#include <cstring>
#include <limits>

#include <fmt/format.h>

#include "las.hpp"
#include "readers.hpp"

namespace lsys::core::io {
namespace {

enum Packet : unsigned { kIndexPacket = 0, kDataPacket = 1, kEmptyPacket = 2 };
constexpr std::size_t kSectionHeader = 32;
constexpr std::uint8_t kCompressedVectorSection = 1;
constexpr std::size_t kBatch = std::size_t{1} << 16;

unsigned bits_for(long long minimum, long long maximum) {
  const auto range = static_cast<std::uint64_t>(maximum) - static_cast<std::uint64_t>(minimum);
  return range == 0 ? 0 : static_cast<unsigned>(std::bit_width(range));
}

void add_fields(const XmlElement& e, const std::string& prefix, const std::string& what,
                unsigned depth, std::vector<E57Field>& out) {
  const std::string_view type = e.type();
  const std::string name = prefix.empty() ? e.name : prefix + "/" + e.name;
  const auto bad = [&](const std::string& why) {
    fail(fmt::format("{}: prototype field {} (XML line {}): {}", what, name, e.line, why));
  };
  if (type == "Structure" || type == "Vector") {
    if (depth > kMaxXmlDepth) bad("nests too deep");
    for (const XmlElement& c : e.children)
      add_fields(c, depth == 0 ? std::string() : name, what, depth + 1, out);
    return;
  }
  E57Field f;
  f.name = name;
  if (type == "Integer" || type == "ScaledInteger") {
    f.kind = type == "Integer" ? E57Field::Kind::Integer : E57Field::Kind::ScaledInteger;
    f.minimum = e57_integer_attribute(e, "minimum", std::numeric_limits<long long>::min(), what);
    f.maximum = e57_integer_attribute(e, "maximum", std::numeric_limits<long long>::max(), what);
    if (f.maximum < f.minimum)
      bad(fmt::format("maximum {} is below minimum {}", f.maximum, f.minimum));
    f.bits = bits_for(f.minimum, f.maximum);
    f.scale = e57_attribute(e, "scale", 1, what);
    f.offset = e57_attribute(e, "offset", 0, what);
  } else if (type == "Float") {
    f.kind = E57Field::Kind::Float;
    const std::string* precision = e.attribute("precision");
    if (precision != nullptr && *precision != "single" && *precision != "double")
      bad(fmt::format("precision '{}' (single or double)", *precision));
    f.single = precision != nullptr && *precision == "single";
    f.bits = f.single ? 32 : 64;
    f.float_minimum = e57_attribute(e, "minimum", 0, what);
    f.float_maximum = e57_attribute(e, "maximum", 0, what);
  } else if (type == "String") {
    f.kind = E57Field::Kind::String;
  } else {
    bad(fmt::format("type '{}' cannot be in a point record", type));
  }
  out.push_back(std::move(f));
}

// One field's bytestream: the bytes received and not yet decoded, the first bit not decoded.
struct Stream {
  std::vector<unsigned char> bytes = std::vector<unsigned char>(8);  // 8 zero bytes of slack
  std::size_t size = 0;
  std::uint64_t bit = 0;

  void append(const char* data, std::size_t n) {
    if (bit >= 8 * 4096) {  // drop what is decoded
      const std::size_t drop = bit / 8;
      std::memmove(bytes.data(), bytes.data() + drop, size - drop);
      size -= drop;
      bit -= 8 * drop;
    }
    bytes.resize(size + n + 8);
    std::memcpy(bytes.data() + size, data, n);
    std::memset(bytes.data() + size + n, 0, 8);
    size += n;
  }
  std::uint64_t bits_left() const { return 8 * static_cast<std::uint64_t>(size) - bit; }
};

// Values the stream holds whole, up to `cap`.
std::uint64_t available(const E57Field& f, const Stream& s, std::uint64_t cap) {
  if (f.kind != E57Field::Kind::String)
    return f.bits == 0 ? cap : std::min(cap, s.bits_left() / f.bits);
  std::uint64_t n = 0;
  for (std::uint64_t at = s.bit / 8; n < cap && at < s.size; ++n) {
    const unsigned char first = s.bytes[at];
    std::uint64_t length, prefix;
    if ((first & 1) == 0) {
      length = first >> 1;
      prefix = 1;
    } else {
      if (s.size - at < 8) break;
      length = uint_at(s.bytes.data() + at, 8) >> 1;
      prefix = 8;
    }
    if (s.size - at - prefix < length) break;
    at += prefix + length;
  }
  return n;
}

// Decodes `n` values of the field into `out`, checking the bounds. Returns the index of a
// value beyond them, or n.
std::size_t decode(const E57Field& f, Stream& s, std::size_t n, std::vector<double>& out) {
  out.resize(n);
  switch (f.kind) {
    case E57Field::Kind::Integer:
    case E57Field::Kind::ScaledInteger: {
      const bool scaled = f.kind == E57Field::Kind::ScaledInteger;
      const std::uint64_t mask =
          f.bits >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << f.bits) - 1;
      const auto range =
          static_cast<std::uint64_t>(f.maximum) - static_cast<std::uint64_t>(f.minimum);
      for (std::size_t i = 0; i < n; ++i) {
        std::uint64_t raw = 0;
        if (f.bits > 0) {
          const unsigned char* at = s.bytes.data() + s.bit / 8;
          const unsigned shift = s.bit % 8;
          raw = uint_at(at, 8) >> shift;
          if (shift + f.bits > 64) raw |= static_cast<std::uint64_t>(at[8]) << (64 - shift);
          raw &= mask;
          s.bit += f.bits;
        }
        if (raw > range) return i;
        const auto v = static_cast<long long>(static_cast<std::uint64_t>(f.minimum) + raw);
        out[i] = scaled ? static_cast<double>(v) * f.scale + f.offset : static_cast<double>(v);
      }
      return n;
    }
    case E57Field::Kind::Float:
      for (std::size_t i = 0; i < n; ++i) {
        const unsigned char* at = s.bytes.data() + s.bit / 8;
        if (f.single) {
          out[i] = std::bit_cast<float>(static_cast<std::uint32_t>(uint_at(at, 4)));
        } else {
          out[i] = std::bit_cast<double>(uint_at(at, 8));
        }
        s.bit += f.bits;
      }
      return n;
    case E57Field::Kind::String:
      for (std::size_t i = 0; i < n; ++i) {
        const unsigned char* at = s.bytes.data() + s.bit / 8;
        const bool long_form = (at[0] & 1) != 0;
        const std::uint64_t length = long_form ? uint_at(at, 8) >> 1 : at[0] >> 1;
        s.bit += 8 * ((long_form ? 8 : 1) + length);
        out[i] = 0;
      }
      return n;
  }
  return n;
}

}  // namespace

std::vector<E57Field> e57_fields(const XmlElement& prototype, const std::string& what) {
  std::vector<E57Field> fields;
  add_fields(prototype, std::string(), what, 0, fields);
  if (fields.empty()) fail(fmt::format("{}: the points' prototype has no fields", what));
  return fields;
}

void read_e57_records(E57Pages& pages, std::uint64_t offset, std::uint64_t records,
                      const std::vector<E57Field>& fields, const std::string& what,
                      const E57Take& take) {
  const std::string& path = pages.path();
  const auto bad = [&](const std::string& why) {
    fail(fmt::format("{}: {}: {}", path, what, why));
  };
  std::string header(kSectionHeader, '\0');
  pages.read(offset, kSectionHeader, header.data(), what);
  const auto* h = reinterpret_cast<const unsigned char*>(header.data());
  if (h[0] != kCompressedVectorSection)
    bad(fmt::format("the section at byte {} is not a compressed vector (id {}, not 1)", offset,
                    h[0]));
  const std::uint64_t length = uint_at(h + 8, 8), data = uint_at(h + 16, 8);
  if (length < kSectionHeader)
    bad(fmt::format("section length {} is shorter than its header", length));
  const std::uint64_t end = pages.advance(offset, length, what);
  if (records > 0 && (data < offset || data >= end))
    bad(fmt::format("its first data packet, at byte {}, lies outside its section (bytes {} to {})",
                    data, offset, end));

  std::uint64_t record_bits = 0;
  for (const E57Field& f : fields) record_bits += f.kind == E57Field::Kind::String ? 8 : f.bits;
  if (record_bits == 0 && records > kBatch)
    bad(fmt::format("it claims {} records that take no bits (every field is constant)", records));

  std::vector<Stream> streams(fields.size());
  std::vector<std::vector<double>> columns(fields.size());
  std::string packet;
  std::uint64_t done = 0, at = data;
  while (done < records) {
    if (at >= end) bad(fmt::format("its packets end after {} of its {} records", done, records));
    const std::string where = fmt::format("the packet at byte {}", at);
    packet.resize(4);
    pages.read(at, 4, packet.data(), what);
    const auto type = static_cast<unsigned char>(packet[0]);
    const std::size_t size =
        uint_at(reinterpret_cast<const unsigned char*>(packet.data()) + 2, 2) + 1;
    if (size < 4) bad(fmt::format("{}: length {} is shorter than a packet header", where, size));
    const std::uint64_t next = pages.advance(at, size, what);
    if (next > end) bad(fmt::format("{} runs past the end of its section", where));
    packet.resize(size);
    pages.read(at, size, packet.data(), what);
    at = next;
    pages.passed(at);
    if (type == kIndexPacket || type == kEmptyPacket) continue;
    if (type != kDataPacket) bad(fmt::format("{}: unknown packet type {}", where, type));
    const auto* p = reinterpret_cast<const unsigned char*>(packet.data());
    if (size < 6) bad(fmt::format("{}: a data packet of {} bytes", where, size));
    const std::uint64_t count = uint_at(p + 4, 2);
    if (count != fields.size())
      bad(fmt::format("{} carries {} bytestreams; the prototype has {} fields", where, count,
                      fields.size()));
    std::size_t from = 6 + 2 * fields.size();
    if (from > size) bad(fmt::format("{}: its bytestream lengths run past its end", where));
    for (std::size_t f = 0; f < fields.size(); ++f) {
      const std::size_t n = uint_at(p + 6 + 2 * f, 2);
      if (from + n > size)
        bad(fmt::format("{}: bytestream {} ({}) runs past the packet's end", where, f + 1,
                        fields[f].name));
      streams[f].append(packet.data() + from, n);
      from += n;
    }
    for (;;) {
      std::uint64_t n = std::min<std::uint64_t>(records - done, kBatch);
      for (std::size_t f = 0; f < fields.size(); ++f)
        n = std::min(n, available(fields[f], streams[f], n));
      if (n == 0) break;
      for (std::size_t f = 0; f < fields.size(); ++f) {
        const std::size_t ok = decode(fields[f], streams[f], n, columns[f]);
        if (ok < n)
          bad(fmt::format("record {}: {} lies beyond its bounds {} to {}", done + ok + 1,
                          fields[f].name, fields[f].minimum, fields[f].maximum));
      }
      take(columns, n);
      done += n;
    }
  }
}

}  // namespace lsys::core::io
