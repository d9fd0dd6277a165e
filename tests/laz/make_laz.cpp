// Writes LAZ files of the point formats and chunk tables `lsys convert` does not write, with
// lsys's LASzip coder, and the points they hold as text (x y z, then r g b for the formats
// with colour, as `lsys convert FILE.laz -o OUT.xyz` prints them):
//   gps.laz     point format 1 (GPS time), variable chunks of 1, 2, 1000, 7 and 30 000 points
//               and the rest;
//   extra.laz   point format 3 (GPS time and colour) with 3 extra bytes, chunks of 10 000.
// GPS times step irregularly and jump past 32 bits; returns, intensities, classes and
// scan angles change from point to point. Usage: make_laz DIR
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>

#include "las.hpp"
#include "laz_write.hpp"

namespace {

using lsys::core::io::LazItems;

using lsys::core::io::put_le;

// A LAS 1.2 header for `n` points of `format` (compressed), `vlr` bytes of records after it.
std::string header(unsigned format, std::size_t record, std::uint32_t n, std::size_t vlr) {
  std::string b = "LASF";
  b.append(20, '\0');
  b += '\x01', b += '\x02';
  b.append(64, ' ');
  put_le<std::uint16_t>(b, 1), put_le<std::uint16_t>(b, 2020), put_le<std::uint16_t>(b, 227);
  put_le<std::uint32_t>(b, static_cast<std::uint32_t>(227 + vlr)), put_le<std::uint32_t>(b, 1);
  b += static_cast<char>(format | 0x80);
  put_le<std::uint16_t>(b, static_cast<std::uint16_t>(record));
  put_le<std::uint32_t>(b, n);
  for (int k = 0; k < 5; ++k) put_le<std::uint32_t>(b, k == 0 ? n : 0);
  for (int k = 0; k < 3; ++k) put_le(b, 0.001);
  put_le(b, 600000.0), put_le(b, 4100000.0), put_le(b, 0.0);
  for (int k = 0; k < 6; ++k) put_le(b, 0.0);  // bounds: not read
  return b;
}

void write(const std::string& dir, const std::string& name, unsigned format, LazItems items,
           std::uint32_t n) {
  std::string records, text;
  double gps = 123456.789;
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto x = static_cast<std::int32_t>(1000 * std::sin(i * 0.01) + i % 17);
    const auto y = static_cast<std::int32_t>(i / 3 - 7000);
    const auto z = static_cast<std::int32_t>(20000 + 500 * std::cos(i * 0.003) - i % 5);
    put_le(records, x), put_le(records, y), put_le(records, z);
    put_le<std::uint16_t>(records, static_cast<std::uint16_t>((i * 37) % 4096));  // intensity
    const unsigned returns = 1 + i % 3, r = 1 + (i / 3) % returns;
    records += static_cast<char>(r | returns << 3 | (i % 11 == 0 ? 0x40 : 0));
    records += static_cast<char>(i % 7 == 0 ? 2 : 1);                           // class
    records += static_cast<char>(static_cast<std::int8_t>((i % 60) - 30));      // angle
    records += static_cast<char>(i % 250 == 0 ? 9 : 0);                         // user data
    put_le<std::uint16_t>(records, static_cast<std::uint16_t>(1 + i / 20000));  // source
    gps += i % 1000 == 999 ? 86400.0 * 365 : 1e-5 * (1 + i % 4);
    if (items.gps_time) put_le(records, gps);
    const std::uint16_t rgb[3] = {static_cast<std::uint16_t>((i * 257) % 65536),
                                  static_cast<std::uint16_t>(65535 - (i * 13) % 65536),
                                  static_cast<std::uint16_t>((i / 100) * 256 % 65536)};
    if (items.rgb)
      for (const std::uint16_t c : rgb) put_le(records, c);
    for (std::size_t k = 0; k < items.extra; ++k) records += static_cast<char>((i + 5 * k) % 256);
    char line[160];
    std::snprintf(line, sizeof line, "%.6f %.6f %.6f", 600000 + 0.001 * x, 4100000 + 0.001 * y,
                  0.001 * z);
    text += line;
    if (items.rgb)
      for (const std::uint16_t c : rgb)
        text += " " + std::to_string(std::lround(c / 65535.0 * 255));
    text += '\n';
  }
  const std::string vlr = lsys::core::io::laszip_record(items);
  std::string file = header(format, items.record(), n, vlr.size()) + vlr;
  file += lsys::core::io::laz_points(records, items, file.size());
  for (const auto& [path, bytes] :
       {std::pair{dir + "/" + name + ".laz", file}, std::pair{dir + "/" + name + ".xyz", text}}) {
    std::FILE* f = std::fopen(path.c_str(), "wb");
    if (f == nullptr || std::fwrite(bytes.data(), 1, bytes.size(), f) != bytes.size()) {
      std::perror(path.c_str());
      std::exit(1);
    }
    std::fclose(f);
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_laz DIR\n");
    return 2;
  }
  LazItems gps;
  gps.gps_time = true;
  gps.variable = true;
  gps.chunks = {1, 2, 1000, 7, 30000, 1u << 30};
  write(argv[1], "gps", 1, gps, 40000);
  LazItems extra;
  extra.gps_time = extra.rgb = true;
  extra.extra = 3;
  extra.chunk_size = 10000;
  write(argv[1], "extra", 3, extra, 25000);
  return 0;
}
