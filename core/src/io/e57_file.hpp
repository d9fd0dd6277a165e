// The E57 file's binary layer (ASTM E2807): its 48-byte header, and its pages of 1024 bytes,
// 1020 of data and a CRC-32C of them (stored big-endian), through which every section's
// logical bytes are read. Offsets in the file are physical (they count the checksums);
// lengths are logical.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "readers.hpp"

namespace lsys::core::io {

constexpr std::uint64_t kE57Page = 1024;
constexpr std::uint64_t kE57PageData = 1020;

// CRC-32C (Castagnoli, reflected, initial value and final xor 0xffffffff) of `bytes`.
std::uint32_t crc32c(std::string_view bytes);

struct E57Header {
  std::uint32_t major = 0, minor = 0;
  std::uint64_t physical_length = 0;
  std::uint64_t xml_offset = 0;  // physical
  std::uint64_t xml_length = 0;  // logical
};

// Reads a file's logical bytes, checking each page's checksum the first time it is read.
// Messages read `path: header: why`, `path: page N: why` (pages counted from 1).
class E57Pages {
 public:
  explicit E57Pages(MappedFile& file);

  const E57Header& header() const { return header_; }
  const std::string& path() const { return file_.path(); }
  // The physical offset `logical` bytes after `physical` (which must lie in a page's data).
  std::uint64_t advance(std::uint64_t physical, std::uint64_t logical, std::string_view what) const;
  // Copies `n` logical bytes from `physical` into `out` and returns the physical offset after
  // them. `what` names the part being read in messages ("the XML section", "scan 2's points").
  std::uint64_t read(std::uint64_t physical, std::size_t n, char* out, std::string_view what);
  // The reader is done with the bytes before `physical` (see MappedFile::passed).
  void passed(std::uint64_t physical) { file_.passed(static_cast<std::size_t>(physical)); }

 private:
  void check_page(std::uint64_t page);

  std::string_view bytes() const { return file_.bytes(); }

  MappedFile& file_;
  E57Header header_;
  std::vector<bool> checked_;
};

}  // namespace lsys::core::io
