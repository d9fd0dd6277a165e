// LAZ writing (write.cpp's .laz): LAS point formats 0 and 2 compressed as LASzip does, with
// the POINT10 and RGB12 items of version 2, in chunks of a fixed size.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace lsys::core::io {

// The LASzip variable-length record (its 54-byte header and payload) for the items of point
// format 0, or 2 with `rgb`.
std::string laszip_record(bool rgb, std::uint32_t chunk_size);

// The point data of a LAZ file whose points begin at byte `start`: the chunk table's offset,
// the chunks of `records` (uncompressed, `record` bytes each) and the chunk table.
std::string laz_points(const std::string& records, std::size_t record, bool rgb,
                       std::uint32_t chunk_size, std::size_t start);

}  // namespace lsys::core::io
