// The E57 header and the checked pages.
#include "e57_file.hpp"

#include <array>
#include <cstring>

#include <fmt/format.h>

#include "las.hpp"
#include "readers.hpp"

namespace lsys::core::io {
namespace {

// Eight tables of 256: the CRC of a byte followed by k zero bytes, for eight bytes a step.
constexpr std::array<std::array<std::uint32_t, 256>, 8> crc_tables() {
  std::array<std::array<std::uint32_t, 256>, 8> t{};
  for (std::uint32_t i = 0; i < 256; ++i) {
    std::uint32_t c = i;
    for (int k = 0; k < 8; ++k) c = (c & 1) ? (c >> 1) ^ 0x82F63B78u : c >> 1;
    t[0][i] = c;
  }
  for (std::size_t k = 1; k < 8; ++k)
    for (std::uint32_t i = 0; i < 256; ++i) t[k][i] = (t[k - 1][i] >> 8) ^ t[0][t[k - 1][i] & 0xff];
  return t;
}
constexpr auto kCrc = crc_tables();

constexpr char kSignature[] = "ASTM-E57";
constexpr std::size_t kHeaderBytes = 48;

// A fuzzing build reads past checksums, so that the fuzzer reaches what they guard.
#ifdef FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION
constexpr bool kChecksums = false;
#else
constexpr bool kChecksums = true;
#endif

}  // namespace

std::uint32_t crc32c(std::string_view bytes) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  std::size_t n = bytes.size();
  std::uint32_t c = 0xffffffffu;
  for (; n >= 8; n -= 8, p += 8) {
    const std::uint32_t lo = c ^ static_cast<std::uint32_t>(uint_at(p, 4));
    const auto hi = static_cast<std::uint32_t>(uint_at(p + 4, 4));
    c = kCrc[7][lo & 0xff] ^ kCrc[6][(lo >> 8) & 0xff] ^ kCrc[5][(lo >> 16) & 0xff] ^
        kCrc[4][lo >> 24] ^ kCrc[3][hi & 0xff] ^ kCrc[2][(hi >> 8) & 0xff] ^
        kCrc[1][(hi >> 16) & 0xff] ^ kCrc[0][hi >> 24];
  }
  for (; n > 0; --n, ++p) c = (c >> 8) ^ kCrc[0][(c ^ *p) & 0xff];
  return c ^ 0xffffffffu;
}

E57Pages::E57Pages(MappedFile& file) : file_(file) {
  const auto bad = [&](const std::string& why) {
    fail(fmt::format("{}: header: {}", path(), why));
  };
  if (bytes().substr(0, 8) != std::string_view(kSignature, 8))
    bad("not an E57 file (no ASTM-E57 signature)");
  if (bytes().size() < kHeaderBytes)
    bad(fmt::format("the file ends inside its 48-byte header ({} bytes)", bytes().size()));
  const auto* b = reinterpret_cast<const unsigned char*>(bytes().data());
  header_.major = static_cast<std::uint32_t>(uint_at(b + 8, 4));
  header_.minor = static_cast<std::uint32_t>(uint_at(b + 12, 4));
  header_.physical_length = uint_at(b + 16, 8);
  header_.xml_offset = uint_at(b + 24, 8);
  header_.xml_length = uint_at(b + 32, 8);
  const std::uint64_t page_size = uint_at(b + 40, 8);
  if (header_.major != 1)
    bad(fmt::format("E57 version {}.{} is not read (only 1.x)", header_.major, header_.minor));
  if (page_size != kE57Page) bad(fmt::format("page size {} (E57 pages are 1024 bytes)", page_size));
  if (header_.physical_length != bytes().size())
    bad(fmt::format("the header says the file is {} bytes, but it is {}{}", header_.physical_length,
                    bytes().size(),
                    header_.physical_length > bytes().size() ? " (cut short?)" : ""));
  if (bytes().size() % kE57Page != 0)
    bad(fmt::format("{} bytes is not a whole number of 1024-byte pages", bytes().size()));
  checked_.assign(bytes().size() / kE57Page, false);
}

std::uint64_t E57Pages::advance(std::uint64_t physical, std::uint64_t logical,
                                std::string_view what) const {
  const std::uint64_t page = physical / kE57Page, in_page = physical % kE57Page;
  if (in_page >= kE57PageData || physical >= bytes().size())
    fail(fmt::format(
        "{}: {} starts at byte {}, {}", path(), what, physical,
        physical >= bytes().size() ? "past the end of the file" : "inside a page's checksum"));
  const std::uint64_t pages = bytes().size() / kE57Page;
  const std::uint64_t end = in_page + logical;  // logical, from the start of `page`
  if (end / kE57PageData > pages - page ||
      (end / kE57PageData == pages - page && end % kE57PageData))
    fail(fmt::format("{}: {} runs past the end of the file", path(), what));
  return (page + end / kE57PageData) * kE57Page + end % kE57PageData;
}

std::uint64_t E57Pages::read(std::uint64_t physical, std::size_t n, char* out,
                             std::string_view what) {
  const std::uint64_t after = advance(physical, n, what);
  while (n > 0) {
    const std::uint64_t page = physical / kE57Page, in_page = physical % kE57Page;
    check_page(page);
    const std::size_t take =
        static_cast<std::size_t>(std::min<std::uint64_t>(n, kE57PageData - in_page));
    std::memcpy(out, bytes().data() + physical, take);
    out += take;
    n -= take;
    physical = (page + 1) * kE57Page;
  }
  return after;
}

void E57Pages::check_page(std::uint64_t page) {
  if (checked_[page]) return;
  const std::string_view data = bytes().substr(page * kE57Page, kE57PageData);
  const auto* stored_at = reinterpret_cast<const unsigned char*>(data.data() + kE57PageData);
  const std::uint32_t stored = static_cast<std::uint32_t>(stored_at[0]) << 24 |
                               static_cast<std::uint32_t>(stored_at[1]) << 16 |
                               static_cast<std::uint32_t>(stored_at[2]) << 8 | stored_at[3];
  const std::uint32_t computed = crc32c(data);
  if (kChecksums && stored != computed)
    fail(fmt::format(
        "{}: page {} (bytes {} to {}): checksum mismatch (stored {:08x}, computed "
        "{:08x}): the file is corrupt",
        path(), page + 1, page * kE57Page, page * kE57Page + kE57Page - 1, stored, computed));
  checked_[page] = true;
}

}  // namespace lsys::core::io
