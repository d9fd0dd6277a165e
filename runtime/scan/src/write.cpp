// write_cloud(): a cloud as binary PLY or as xyz text, through core's atomic output file.
#include <bit>
#include <cctype>
#include <cstdio>

#include <fmt/format.h>

#include "lsys/core/files.hpp"
#include "lsys/scan/scan.hpp"

namespace lsys::scan {

namespace {

constexpr std::size_t kPointBytes = 14;  // float x y z, uchar station, uchar leaf

void put_le(std::string& b, float v) {
  const auto u = std::bit_cast<std::uint32_t>(v);
  for (int i = 0; i < 4; ++i) b.push_back(static_cast<char>((u >> (8 * i)) & 0xffu));
}

bool ends_with(const std::string& s, const std::string& suffix) {
  if (s.size() < suffix.size()) return false;
  for (std::size_t i = 0; i < suffix.size(); ++i) {
    const char c = s[s.size() - suffix.size() + i];
    if (std::tolower(static_cast<unsigned char>(c)) != suffix[i]) return false;
  }
  return true;
}

}  // namespace

void write_cloud(const Cloud& c, const std::string& path) {
  if (c.xyz.size() != 3 * c.station.size() || c.leaf.size() != c.station.size())
    throw ScanError("write_cloud: the xyz, station and leaf sizes disagree");
  for (std::uint32_t s : c.station)
    if (s > 255) throw ScanError("write_cloud: a station index does not fit a uchar");
  const std::size_t n = c.station.size();
  if (ends_with(path, ".ply")) {
    core::write_atomically(path, [&](std::FILE* f) {
      fmt::print(f,
                 "ply\nformat binary_little_endian 1.0\ncomment lsys virtual scan\n"
                 "element vertex {}\nproperty float x\nproperty float y\nproperty float z\n"
                 "property uchar station\nproperty uchar leaf\nend_header\n",
                 n);
      std::string b;
      constexpr std::size_t kBlock = 1 << 16;
      b.reserve(kBlock * kPointBytes);
      for (std::size_t i = 0; i < n; ++i) {
        put_le(b, c.xyz[3 * i]);
        put_le(b, c.xyz[3 * i + 1]);
        put_le(b, c.xyz[3 * i + 2]);
        b.push_back(static_cast<char>(c.station[i]));
        b.push_back(static_cast<char>(c.leaf[i]));
        if (b.size() >= kBlock * kPointBytes || i + 1 == n) {
          std::fwrite(b.data(), 1, b.size(), f);
          b.clear();
        }
      }
    });
  } else if (ends_with(path, ".xyz")) {
    core::write_atomically(path, [&](std::FILE* f) {
      for (std::size_t i = 0; i < n; ++i)
        fmt::print(f, "{} {} {} {} {}\n", c.xyz[3 * i], c.xyz[3 * i + 1], c.xyz[3 * i + 2],
                   c.station[i], unsigned{c.leaf[i]});
    });
  } else {
    throw ScanError(fmt::format("write_cloud: '{}' is neither .ply nor .xyz", path));
  }
}

}  // namespace lsys::scan
