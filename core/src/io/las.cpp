// The LAS reader: versions 1.0 to 1.4, point data formats 0 to 10, records of the header's
// length (extra bytes skipped). X, Y and Z are read, the first 12 bytes of every format:
// file coordinate = int32 * scale + offset; and the colour of the formats that have one. The
// origin is the header's offset, unless the first point lies more than 10 km from it (an
// offset of 0 with UTM coordinates): then that point, rounded to a metre. Messages read
// `path: header: what` and `path: point N: what`. Compressed points (LAZ) are laz.cpp's.
#include "las.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include <fmt/format.h>

namespace lsys::core::io {
namespace {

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
  const std::size_t header_size = h.header_size = uint_at(b + 94, 2);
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
  // LASzip marks its files by the format byte's top bit (early writers, the next one).
  h.compressed = (format_byte & 0xC0) != 0;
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
}

// The uncompressed records fit where they lie: they end where the next data begins.
void check_room(std::string_view bytes, const std::string& path, const LasHeader& h) {
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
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

LasHeader read_header(std::string_view bytes, const std::string& path) {
  LasHeader h = layout_of(bytes, path);
  read_counts(bytes, path, h);
  return h;
}

void start_points(const LasHeader& h, const unsigned char* first, Sink& sink) {
  Eigen::Vector3d p;
  for (int i = 0; i < 3; ++i) p[i] = int32_at(first + 4 * i) * h.scale[i] + h.offset[i];
  sink.set_origin((p - h.offset).cwiseAbs().maxCoeff() > 1e4 ? nearest_metre(p) : h.offset);
  sink.reserve(static_cast<std::size_t>(h.count));
}

void add_record(const LasHeader& h, const unsigned char* rec, std::uint64_t n,
                const std::string& path, Sink& sink) {
  const Eigen::Vector3d q(int32_at(rec) * h.scale.x() + h.offset.x(),
                          int32_at(rec + 4) * h.scale.y() + h.offset.y(),
                          int32_at(rec + 8) * h.scale.z() + h.offset.z());
  const std::size_t colour_at = kColourAt[h.format];
  Sink::Rgb rgb;
  for (int c = 0; c < 3 && colour_at > 0; ++c)
    rgb[c] = static_cast<float>(uint_at(rec + colour_at + 2 * c, 2));
  Sink::Attributes a;
  a.intensity = static_cast<float>(uint_at(rec + 12, 2)) / 65535.0f;
  if (h.format < 6) {
    a.return_number = rec[14] & 7, a.return_count = (rec[14] >> 3) & 7;
    a.classification = rec[15] & 31;
  } else {
    a.return_number = rec[14] & 15, a.return_count = rec[14] >> 4;
    a.classification = rec[16];
  }
  if (const char* why = sink.add(q, colour_at > 0 ? &rgb : nullptr, a))
    fail(fmt::format("{}: point {}: {}", path, n + 1, why));
}

void finish_points(Sink& sink) {
  sink.scale_colours(sink.top_colour() > kByteColour ? kShortColour : kByteColour);
}

void read_las(MappedFile& file, Sink& sink) {
  const std::string& path = file.path();
  const std::string_view bytes = file.bytes();
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  const LasHeader h = read_header(bytes, path);
  if (h.compressed) {
    read_laz(file, h, sink);
    return;
  }
  check_room(bytes, path, h);
  if (h.count == 0) return;
  const unsigned char* p = b + h.start;
  start_points(h, p, sink);
  for (std::uint64_t n = 0; n < h.count; ++n, p += h.record) {
    add_record(h, p, n, path, sink);
    file.passed(static_cast<std::size_t>(p - b));
  }
  finish_points(sink);
}

}  // namespace lsys::core::io
