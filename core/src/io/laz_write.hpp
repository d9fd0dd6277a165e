// LAZ writing: LAS point formats 0 to 3 (and extra bytes) compressed as LASzip does, with the
// items of version 2, in chunks of a fixed size or of sizes listed in the chunk table.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace lsys::core::io {

// The items after POINT10 and the chunks: `chunk_size` points each (the last fewer), or,
// when `variable`, the sizes of `chunks` in turn.
struct LazItems {
  bool gps_time = false, rgb = false;
  std::size_t extra = 0;
  bool variable = false;
  std::uint32_t chunk_size = 50000;
  std::vector<std::uint32_t> chunks;
  std::size_t record() const { return 20 + (gps_time ? 8 : 0) + (rgb ? 6 : 0) + extra; }
};

// The LASzip variable-length record (its 54-byte header and payload).
std::string laszip_record(const LazItems& items);

// The point data of a LAZ file whose points begin at byte `start`: the chunk table's offset,
// the chunks of `records` (uncompressed, items.record() bytes each) and the chunk table.
std::string laz_points(const std::string& records, const LazItems& items, std::size_t start);

}  // namespace lsys::core::io
