// The LAS reader: versions 1.0 to 1.4, point data formats 0 to 10, records of the header's
// length (extra bytes skipped). X, Y and Z are read, the first 12 bytes of every format:
// file coordinate = int32 * scale + offset; and the colour of the formats that have one. The
// origin is the header's offset, unless the first point lies more than 10 km from it (an
// offset of 0 with UTM coordinates): then that point, rounded to a metre. Messages read
// `path: header: what` and `path: point N: what`.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include <fmt/format.h>

#include "readers.hpp"

namespace lsys::core::io {
namespace {

std::uint64_t uint_at(const unsigned char* b, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = v << 8 | b[i];
  return v;
}

double double_at(const unsigned char* b) {
  std::uint64_t bits = uint_at(b, 8);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

std::int32_t int32_at(const unsigned char* b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(uint_at(b, 4)));
}

// What the public header block says about the points.
struct LasHeader {
  unsigned minor = 0;
  unsigned format = 0;
  std::size_t record = 0;   // bytes a point
  std::uint64_t start = 0;  // offset of the first point
  std::uint64_t count = 0;
  Eigen::Vector3d scale, offset;
};

// The bytes of a point record in each point data format, and where its colour (three 16-bit
// values) starts, 0 for the formats without colour.
constexpr std::size_t kRecord[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
constexpr std::size_t kColourAt[11] = {0, 0, 20, 28, 0, 28, 0, 30, 30, 0, 30};
// The full scale of the 16-bit colours the specification asks for; and of 8-bit ones, which
// colours whose values all stay at or below it are taken to be (a common writer's habit).
constexpr float kShortColour = 65535;
constexpr float kByteColour = 255;

[[noreturn]] void bad(const std::string& path, const std::string& what) {
  fail(fmt::format("{}: header: {}", path, what));
}

// The version, the point data's offset, format and record size.
LasHeader layout_of(std::string_view bytes, const std::string& path) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  if (bytes.size() < 4 || bytes.substr(0, 4) != "LASF") {
    bad(path, "not a LAS file (no 'LASF' signature)");
  }
  if (bytes.size() < 227) {
    bad(path, fmt::format("the file ends inside the header ({} bytes)", bytes.size()));
  }
  LasHeader h;
  const unsigned major = b[24];
  h.minor = b[25];
  if (major != 1 || h.minor > 4) {
    bad(path, fmt::format("unsupported LAS version {}.{}", major, h.minor));
  }
  const std::size_t header_size = uint_at(b + 94, 2);
  const std::size_t needed = h.minor >= 4 ? 375 : h.minor == 3 ? 235 : 227;
  if (header_size < needed) {
    bad(path, fmt::format("the header size {} is less than a LAS {}.{} header's {} bytes",
                          header_size, major, h.minor, needed));
  }
  if (bytes.size() < header_size) {
    bad(path,
        fmt::format("the file ends inside the header ({} of {} bytes)", bytes.size(), header_size));
  }
  h.start = uint_at(b + 96, 4);
  if (h.start < header_size || h.start > bytes.size()) {
    bad(path, fmt::format("the point data offset {} is not between the header's end and the "
                          "file's",
                          h.start));
  }
  const unsigned format_byte = b[104];
  if ((format_byte & 0xC0) != 0) {
    bad(path, fmt::format("the points are LAZ-compressed (format byte 0x{:02x}); decompress them "
                          "with `laszip -i in.laz -o out.las` or CloudCompare",
                          format_byte));
  }
  h.format = format_byte & 0x3F;
  if (h.format > 10) bad(path, fmt::format("unknown point data format {}", h.format));
  h.record = uint_at(b + 105, 2);
  if (h.record < kRecord[h.format]) {
    bad(path, fmt::format("point format {} records have at least {} bytes, the header says {}",
                          h.format, kRecord[h.format], h.record));
  }
  return h;
}

// The point count, the scales and offsets, and the check that the records fit where they lie.
void read_counts(std::string_view bytes, const std::string& path, LasHeader& h) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::uint64_t legacy = uint_at(b + 107, 4);
  h.count = legacy;
  if (h.minor >= 4) {
    h.count = uint_at(b + 247, 8);
    if (legacy != 0 && legacy != h.count) {
      bad(path, fmt::format("the legacy point count {} disagrees with the 64-bit count {}", legacy,
                            h.count));
    }
  }
  for (int i = 0; i < 3; ++i) {
    h.scale[i] = double_at(b + 131 + 8 * i);
    h.offset[i] = double_at(b + 155 + 8 * i);
    if (!std::isfinite(h.scale[i]) || h.scale[i] == 0 || !std::isfinite(h.offset[i])) {
      bad(path, fmt::format("bad scale {} or offset {} for {}", h.scale[i], h.offset[i], "xyz"[i]));
    }
  }
  // The records end where the next data begins: waveforms (1.3), extended VLRs (1.4) or the end.
  std::uint64_t limit = bytes.size();
  if (h.minor >= 3) {
    std::uint64_t waveforms = uint_at(b + 227, 8);
    if (waveforms > h.start) limit = std::min(limit, waveforms);
  }
  if (h.minor >= 4 && uint_at(b + 243, 4) > 0) {
    std::uint64_t evlrs = uint_at(b + 235, 8);
    if (evlrs > h.start) limit = std::min(limit, evlrs);
  }
  const std::uint64_t room = (limit - h.start) / h.record;
  if (h.count > room) {
    if (limit < bytes.size()) {
      bad(path, fmt::format("{} points of {} bytes run past byte {}, where the next data begins",
                            h.count, h.record, limit));
    }
    fail(fmt::format("{}: point {}: the file ends at point {} of {}", path, room + 1, room + 1,
                     h.count));
  }
  if (room > h.count) {
    bad(path, fmt::format("the header says {} points but the file holds {}", h.count, room));
  }
}

}  // namespace

void read_las(MappedFile& file, Sink& sink) {
  const std::string& path = file.path();
  const std::string_view bytes = file.bytes();
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  LasHeader h = layout_of(bytes, path);
  read_counts(bytes, path, h);
  if (h.count == 0) return;

  const unsigned char* p = b + h.start;
  Eigen::Vector3d first;
  for (int i = 0; i < 3; ++i) first[i] = int32_at(p + 4 * i) * h.scale[i] + h.offset[i];
  if ((first - h.offset).cwiseAbs().maxCoeff() > 1e4) {
    sink.set_origin(nearest_metre(first));
  } else {
    sink.set_origin(h.offset);
  }
  sink.reserve(static_cast<std::size_t>(h.count));
  const std::size_t colour_at = kColourAt[h.format];
  for (std::uint64_t n = 0; n < h.count; ++n, p += h.record) {
    Eigen::Vector3d q(int32_at(p) * h.scale.x() + h.offset.x(),
                      int32_at(p + 4) * h.scale.y() + h.offset.y(),
                      int32_at(p + 8) * h.scale.z() + h.offset.z());
    Sink::Rgb rgb;
    for (int c = 0; c < 3 && colour_at > 0; ++c) {
      rgb[c] = static_cast<float>(uint_at(p + colour_at + 2 * c, 2));
    }
    if (const char* why = sink.add(q, colour_at > 0 ? &rgb : nullptr)) {
      fail(fmt::format("{}: point {}: {}", path, n + 1, why));
    }
    file.passed(static_cast<std::size_t>(p - b));
  }
  sink.scale_colours(sink.top_colour() > kByteColour ? kShortColour : kByteColour);
}

}  // namespace lsys::core::io
