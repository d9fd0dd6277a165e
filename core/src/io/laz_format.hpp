// What the LAZ reader (laz.cpp) and writer (laz_write.cpp) share: how the LASzip record
// names itself and its items, and the layout of the items in a point's record.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string_view>
#include <vector>

namespace lsys::core::io {

// The LASzip variable-length record: its user, record id and the 54 bytes of a VLR header.
inline constexpr std::string_view kLaszipUser = "laszip encoded";
inline constexpr std::uint16_t kLaszipRecord = 22204;
inline constexpr std::size_t kVlrHeader = 54;
// Compressors: points one after another in chunks (formats 0-5; 1 would be one chunk), and
// chunks of layers (formats 6-10).
inline constexpr std::uint16_t kPointwiseChunked = 2, kLayeredChunked = 3;
// The chunk size that says the chunk table lists each chunk's points.
inline constexpr std::uint32_t kVariableChunks = 0xFFFFFFFFu;
// Item types, and the versions of them read and written: 2 for the pointwise items, 3 for the
// layered ones.
inline constexpr std::uint16_t kByte = 0, kPoint10 = 6, kGpsTime11 = 7, kRgb12 = 8;
inline constexpr std::uint16_t kPoint14 = 10, kRgb14 = 11, kRgbNir14 = 12, kByte14 = 14;
inline constexpr std::uint16_t kItemVersion = 2, kLayeredVersion = 3;

// The items of a record and the chunks: POINT10 (with GPSTIME11 when `gps_time`) or, when
// `point14`, POINT14 (its GPS time inside); then the colour (with near infrared when `nir`)
// and extra bytes. Chunks of `chunk_size` points (the last fewer), or, when `variable`, as
// many as the chunk table lists (a writer takes them from `chunks`).
struct LazItems {
  bool point14 = false, gps_time = false, rgb = false, nir = false;
  std::size_t extra = 0;  // bytes after the others
  bool variable = false;
  std::uint32_t chunk_size = 50000;
  std::vector<std::uint32_t> chunks;
  std::size_t rgb_at() const { return point14 ? 30 : gps_time ? 28 : 20; }
  std::size_t extra_at() const { return rgb_at() + (rgb ? (nir ? 8 : 6) : 0); }
  std::size_t record() const { return extra_at() + extra; }
};

}  // namespace lsys::core::io
