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
// Compressors: points one after another in chunks (1: one chunk; 3: layered, formats 6-10).
inline constexpr std::uint16_t kPointwiseChunked = 2;
// The chunk size that says the chunk table lists each chunk's points.
inline constexpr std::uint32_t kVariableChunks = 0xFFFFFFFFu;
// Item types, and the version of them read and written.
inline constexpr std::uint16_t kByte = 0, kPoint10 = 6, kGpsTime11 = 7, kRgb12 = 8;
inline constexpr std::uint16_t kItemVersion = 2;

// The items after POINT10 and the chunks: `chunk_size` points each (the last fewer), or,
// when `variable`, as many as the chunk table lists (a writer takes them from `chunks`).
struct LazItems {
  bool gps_time = false, rgb = false;
  std::size_t extra = 0;  // bytes after the others
  bool variable = false;
  std::uint32_t chunk_size = 50000;
  std::vector<std::uint32_t> chunks;
  std::size_t rgb_at() const { return gps_time ? 28 : 20; }
  std::size_t extra_at() const { return rgb_at() + (rgb ? 6 : 0); }
  std::size_t record() const { return extra_at() + extra; }
};

}  // namespace lsys::core::io
