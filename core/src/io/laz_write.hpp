// LAZ writing: LAS point formats 0 to 3 (and extra bytes) compressed as LASzip does, with the
// items of version 2, and formats 6 to 8 with the layered items of version 3, in chunks of a
// fixed size or of sizes listed in the chunk table.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "laz_format.hpp"

namespace lsys::core::io {

// The LASzip variable-length record (its 54-byte header and payload).
std::string laszip_record(const LazItems& items);

// The point data of a LAZ file whose points begin at byte `start`: the chunk table's offset,
// the chunks of `records` (uncompressed, items.record() bytes each) and the chunk table.
std::string laz_points(const std::string& records, const LazItems& items, std::size_t start);

}  // namespace lsys::core::io
