// Writes LAZ files of the point formats and chunk tables `lsys convert` does not write, with
// lsys's LASzip coder, the points they hold as text (x y z, then r g b for the formats with
// colour, as `lsys convert FILE.laz -o OUT.xyz` prints them) and their records in hex (NAME.hex,
// a line a record):
//   gps.laz     point format 1 (GPS time), variable chunks of 1, 2, 1000, 7 and 30 000 points
//               and the rest;
//   extra.laz   point format 3 (GPS time and colour) with 3 extra bytes, chunks of 10 000;
//   f6.laz      point format 6 (LAS 1.4, layered chunks of 8000, the last of one point);
//   f7.laz      point format 7 (colour), variable chunks of 1, 5 and 3000 points and the rest;
//   f8.laz      point format 8 (colour and near infrared) with 3 extra bytes, chunks of 5000.
// GPS times step irregularly and jump past 32 bits; returns, intensities, classes and
// scan angles change from point to point; formats 6 to 8 switch between four scanner
// channels and leave some layers unchanged. Usage: make_laz DIR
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

// A LAS header for `n` points of `format` (compressed), `vlr` bytes of records after it: LAS
// 1.2, or 1.4 for formats 6 and later (whose legacy counts are 0).
std::string header(unsigned format, std::size_t record, std::uint32_t n, std::size_t vlr) {
  const bool v14 = format >= 6;
  const std::uint16_t size = v14 ? 375 : 227;
  std::string b = "LASF";
  b.append(20, '\0');
  b += '\x01', b += v14 ? '\x04' : '\x02';
  b.append(64, ' ');
  put_le<std::uint16_t>(b, 1), put_le<std::uint16_t>(b, 2020), put_le<std::uint16_t>(b, size);
  put_le<std::uint32_t>(b, static_cast<std::uint32_t>(size + vlr)), put_le<std::uint32_t>(b, 1);
  b += static_cast<char>(format | 0x80);
  put_le<std::uint16_t>(b, static_cast<std::uint16_t>(record));
  put_le<std::uint32_t>(b, v14 ? 0 : n);
  for (int k = 0; k < 5; ++k) put_le<std::uint32_t>(b, k == 0 && !v14 ? n : 0);
  for (int k = 0; k < 3; ++k) put_le(b, 0.001);
  put_le(b, 600000.0), put_le(b, 4100000.0), put_le(b, 0.0);
  for (int k = 0; k < 6; ++k) put_le(b, 0.0);  // bounds: not read
  if (v14) {
    b.append(20, '\0');  // waveforms, extended records and their count: none
    put_le<std::uint64_t>(b, n);
    for (int k = 0; k < 15; ++k) put_le<std::uint64_t>(b, k == 0 ? n : 0);
  }
  return b;
}

// Point i's format-6 fields: four scanner channels in runs, up to 15 returns, classes past 31,
// flags, a scan angle that changes now and then, a constant user data byte (its layer stays
// empty) and GPS times that jump.
void point14(std::uint32_t i, std::int32_t x, std::int32_t y, std::int32_t z, double gps,
             std::string& records) {
  put_le(records, x), put_le(records, y), put_le(records, z);
  put_le<std::uint16_t>(records, static_cast<std::uint16_t>((i * 37) % 65536));
  const unsigned returns = 1 + i % 15, r = 1 + (i / 15) % returns;
  records += static_cast<char>(r | returns << 4);
  const unsigned channel = (i / 7) % 5 == 4 ? 3 : (i / 7) % 3;
  records += static_cast<char>((i % 13 == 0 ? 5 : 0) | channel << 4 | (i % 2) << 6 |
                               (i % 97 == 0 ? 1 : 0) << 7);
  records += static_cast<char>(i % 200 == 0 ? 140 : i % 7 == 0 ? 2 : 1);  // class
  records += '\0';                                                        // user data
  put_le<std::int16_t>(records, static_cast<std::int16_t>(i % 50 == 0 ? (i % 3000) - 1500 : 0));
  put_le<std::uint16_t>(records, static_cast<std::uint16_t>(1 + i / 20000));  // source
  put_le(records, gps);
}

void write(const std::string& dir, const std::string& name, unsigned format, LazItems items,
           std::uint32_t n) {
  std::string records, text;
  double gps = 123456.789;
  for (std::uint32_t i = 0; i < n; ++i) {
    const auto x = static_cast<std::int32_t>(1000 * std::sin(i * 0.01) + i % 17);
    const auto y = static_cast<std::int32_t>(i / 3 - 7000);
    const auto z = static_cast<std::int32_t>(20000 + 500 * std::cos(i * 0.003) - i % 5);
    gps += i % 1000 == 999 ? 86400.0 * 365 : 1e-5 * (1 + i % 4);
    if (items.point14) {
      point14(i, x, y, z, gps, records);
    } else {
      put_le(records, x), put_le(records, y), put_le(records, z);
      put_le<std::uint16_t>(records, static_cast<std::uint16_t>((i * 37) % 4096));  // intensity
      const unsigned returns = 1 + i % 3, r = 1 + (i / 3) % returns;
      records += static_cast<char>(r | returns << 3 | (i % 11 == 0 ? 0x40 : 0));
      records += static_cast<char>(i % 7 == 0 ? 2 : 1);                           // class
      records += static_cast<char>(static_cast<std::int8_t>((i % 60) - 30));      // angle
      records += static_cast<char>(i % 250 == 0 ? 9 : 0);                         // user data
      put_le<std::uint16_t>(records, static_cast<std::uint16_t>(1 + i / 20000));  // source
      if (items.gps_time) put_le(records, gps);
    }
    const std::uint16_t rgb[3] = {static_cast<std::uint16_t>((i * 257) % 65536),
                                  static_cast<std::uint16_t>(65535 - (i * 13) % 65536),
                                  static_cast<std::uint16_t>((i / 100) * 256 % 65536)};
    if (items.rgb)
      for (const std::uint16_t c : rgb) put_le(records, c);
    if (items.nir) put_le<std::uint16_t>(records, static_cast<std::uint16_t>(i * 7919 % 65536));
    for (std::size_t k = 0; k < items.extra; ++k)  // the second byte constant: its layer empty
      records += static_cast<char>(k == 1 ? 77 : (i + 5 * k) % 256);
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
  std::string hex;  // every record's bytes, as `lazperf-dump.js --hex` prints them
  for (std::size_t at = 0; at < records.size(); at += items.record()) {
    for (std::size_t k = 0; k < items.record(); ++k) {
      char two[3];
      std::snprintf(two, sizeof two, "%02x", static_cast<unsigned char>(records[at + k]));
      hex += two;
    }
    hex += '\n';
  }
  for (const auto& [path, bytes] :
       {std::pair{dir + "/" + name + ".laz", file}, std::pair{dir + "/" + name + ".xyz", text},
        std::pair{dir + "/" + name + ".hex", hex}}) {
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
  LazItems f6;
  f6.point14 = true;
  f6.chunk_size = 8000;
  write(argv[1], "f6", 6, f6, 20001);  // a last chunk of one point
  LazItems f7 = f6;
  f7.rgb = true;
  f7.variable = true;
  f7.chunks = {1, 5, 3000, 1u << 30};
  write(argv[1], "f7", 7, f7, 12000);
  LazItems f8 = f6;
  f8.rgb = f8.nir = true;
  f8.extra = 3;
  f8.chunk_size = 5000;
  write(argv[1], "f8", 8, f8, 11000);
  return 0;
}
