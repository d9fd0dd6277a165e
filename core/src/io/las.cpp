// The LAS reader: versions 1.0 to 1.4, point data formats 0 to 10, records of the header's
// length (extra bytes skipped). Only X, Y and Z are read, the first 12 bytes of every format:
// file coordinate = int32 * scale + offset. The origin is the header's offset, unless the
// first point lies more than 10 km from it (an offset of 0 with UTM coordinates): then that
// point, rounded to a metre. Messages read `path: header: what` and `path: point N: what`.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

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

}  // namespace

void read_las(MappedFile& file, Sink& sink) {
  const std::string& path = file.path();
  const std::string_view bytes = file.bytes();
  const auto* b = reinterpret_cast<const unsigned char*>(bytes.data());
  auto bad = [&](const std::string& what) { fail(fmt::format("{}: header: {}", path, what)); };

  if (bytes.size() < 4 || bytes.substr(0, 4) != "LASF") bad("not a LAS file (no 'LASF' signature)");
  if (bytes.size() < 227) {
    bad(fmt::format("the file ends inside the header ({} bytes)", bytes.size()));
  }
  const unsigned major = b[24], minor = b[25];
  if (major != 1 || minor > 4) bad(fmt::format("unsupported LAS version {}.{}", major, minor));
  const std::size_t header_size = uint_at(b + 94, 2);
  const std::size_t needed = minor >= 4 ? 375 : minor == 3 ? 235 : 227;
  if (header_size < needed) {
    bad(fmt::format("the header size {} is less than a LAS {}.{} header's {} bytes", header_size,
                    major, minor, needed));
  }
  if (bytes.size() < header_size) {
    bad(fmt::format("the file ends inside the header ({} of {} bytes)", bytes.size(), header_size));
  }
  const std::uint64_t start = uint_at(b + 96, 4);
  if (start < header_size || start > bytes.size()) {
    bad(fmt::format("the point data offset {} is not between the header's end and the file's",
                    start));
  }
  const unsigned format_byte = b[104];
  if ((format_byte & 0xC0) != 0) {
    bad(
        fmt::format("the points are LAZ-compressed (format byte 0x{:02x}); decompress them "
                    "with `laszip -i in.laz -o out.las` or CloudCompare",
                    format_byte));
  }
  const unsigned format = format_byte & 0x3F;
  static constexpr std::size_t kRecord[11] = {20, 28, 26, 34, 57, 63, 30, 36, 38, 59, 67};
  if (format > 10) bad(fmt::format("unknown point data format {}", format));
  const std::size_t record = uint_at(b + 105, 2);
  if (record < kRecord[format]) {
    bad(fmt::format("point format {} records have at least {} bytes, the header says {}", format,
                    kRecord[format], record));
  }
  const std::uint64_t legacy = uint_at(b + 107, 4);
  std::uint64_t count = legacy;
  if (minor >= 4) {
    count = uint_at(b + 247, 8);
    if (legacy != 0 && legacy != count) {
      bad(fmt::format("the legacy point count {} disagrees with the 64-bit count {}", legacy,
                      count));
    }
  }
  Eigen::Vector3d scale, offset;
  for (int i = 0; i < 3; ++i) {
    scale[i] = double_at(b + 131 + 8 * i);
    offset[i] = double_at(b + 155 + 8 * i);
    if (!std::isfinite(scale[i]) || scale[i] == 0 || !std::isfinite(offset[i])) {
      bad(fmt::format("bad scale {} or offset {} for {}", scale[i], offset[i], "xyz"[i]));
    }
  }

  // The records end where the next data begins: waveforms (1.3), extended VLRs (1.4) or the end.
  std::uint64_t limit = bytes.size();
  if (minor >= 3) {
    std::uint64_t waveforms = uint_at(b + 227, 8);
    if (waveforms > start) limit = std::min(limit, waveforms);
  }
  if (minor >= 4 && uint_at(b + 243, 4) > 0) {
    std::uint64_t evlrs = uint_at(b + 235, 8);
    if (evlrs > start) limit = std::min(limit, evlrs);
  }
  const std::uint64_t room = (limit - start) / record;
  if (count > room) {
    if (limit < bytes.size()) {
      bad(fmt::format("{} points of {} bytes run past byte {}, where the next data begins", count,
                      record, limit));
    }
    fail(fmt::format("{}: point {}: the file ends at point {} of {}", path, room + 1, room + 1,
                     count));
  }
  if (room > count) {
    bad(fmt::format("the header says {} points but the file holds {}", count, room));
  }
  if (count == 0) return;

  const unsigned char* p = b + start;
  Eigen::Vector3d first;
  for (int i = 0; i < 3; ++i) first[i] = int32_at(p + 4 * i) * scale[i] + offset[i];
  if ((first - offset).cwiseAbs().maxCoeff() > 1e4) {
    sink.set_origin(nearest_metre(first));
  } else {
    sink.set_origin(offset);
  }
  sink.reserve(static_cast<std::size_t>(count));
  for (std::uint64_t n = 0; n < count; ++n, p += record) {
    Eigen::Vector3d q(int32_at(p) * scale.x() + offset.x(),
                      int32_at(p + 4) * scale.y() + offset.y(),
                      int32_at(p + 8) * scale.z() + offset.z());
    if (const char* why = sink.add(q)) fail(fmt::format("{}: point {}: {}", path, n + 1, why));
    file.passed(static_cast<std::size_t>(p - b));
  }
}

}  // namespace lsys::core::io
