// LAZ of point formats 6 to 8 (LASzip's layered chunks) round trip through core's coder and
// reader, without laz-perf: tests/laz checks the same coder against it. Points switch between
// scanner channels, so that the contexts, their switches and left-out layers are all used.
#include <doctest/doctest.h>

#include "../../core/src/io/las.hpp"
#include "../../core/src/io/laz_write.hpp"
#include "cloud_files.hpp"

using namespace cloud_files;

namespace {

// `n` format-8 records (30 bytes of POINT14, RGB, near infrared, one extra byte): channel
// (i / 5) % 4 except every seventh run on channel 0; 1 to 15 returns; classes 1, 2 or 140;
// a constant user data byte, so that its layer is left out.
std::string records14(std::uint32_t n) {
  std::string b;
  for (std::uint32_t i = 0; i < n; ++i) {
    using lsys::core::io::put_le;
    put_le<std::int32_t>(b, static_cast<std::int32_t>(1000 + 13 * i));
    put_le<std::int32_t>(b, static_cast<std::int32_t>(-500 + 7 * (i % 101)));
    put_le<std::int32_t>(b, static_cast<std::int32_t>(3000 + (i % 17)));
    put_le<std::uint16_t>(b, static_cast<std::uint16_t>(i * 331));
    const unsigned returns = 1 + i % 15, r = 1 + (i / 15) % returns;
    b += static_cast<char>(r | returns << 4);
    const unsigned channel = (i / 5) % 7 == 6 ? 0 : (i / 5) % 4;
    b += static_cast<char>(channel << 4);
    b += static_cast<char>(i % 9 == 0 ? 140 : i % 2 ? 1 : 2);
    b += '\x05';  // user data
    put_le<std::int16_t>(b, 0), put_le<std::uint16_t>(b, 7);
    put_le<double>(b, 1000.0 + 0.001 * (i / 3));
    for (int c = 0; c < 4; ++c)
      put_le<std::uint16_t>(b, static_cast<std::uint16_t>(i * (c + 1) * 97));
    b += static_cast<char>(i % 256);
  }
  return b;
}

// A LAS 1.4 header for `n` compressed points of format 8 and 39 bytes, the LASzip record after.
std::string header14(std::uint32_t n, const std::string& vlr) {
  Las las;
  las.minor = 4;
  las.format = 8 | 0x80;
  las.record = 39;
  las.legacy = 0;
  las.count = n;
  std::string h = las.bytes();
  const auto vlr_count = std::uint32_t{1};
  const auto start = static_cast<std::uint32_t>(h.size() + vlr.size());
  std::memcpy(h.data() + 96, &start, 4);
  std::memcpy(h.data() + 100, &vlr_count, 4);
  return h + vlr;
}

}  // namespace

TEST_CASE("read_cloud: LAZ point format 8 in layered chunks, as core's coder wrote it") {
  TempDir dir("laz14");
  constexpr std::uint32_t n = 2501;  // chunks of 1000, the last of one point
  lsys::core::io::LazItems items;
  items.point14 = items.rgb = items.nir = true;
  items.extra = 1;
  items.chunk_size = 1000;
  const std::string records = records14(n);
  REQUIRE(records.size() == std::size_t{n} * items.record());
  const std::string vlr = lsys::core::io::laszip_record(items);
  std::string file = header14(n, vlr);
  file += lsys::core::io::laz_points(records, items, file.size());
  ReadOptions all;
  all.colours = all.attributes = true;
  const PointCloud c = read_cloud(dir.file("f8.laz", file), all);
  REQUIRE(c.points.size() == n);
  REQUIRE(c.classification.size() == n);
  REQUIRE(c.rgb.size() == n);
  for (std::uint32_t i = 0; i < n; ++i) {
    CAPTURE(i);
    const unsigned char* r = reinterpret_cast<const unsigned char*>(records.data()) + i * 39;
    std::int32_t x;
    std::memcpy(&x, r, 4);
    CHECK(to_file_frame(c, c.points[i].cast<double>()).x() == doctest::Approx(0.001 * x));
    CHECK(c.return_number[i] == (r[14] & 15));
    CHECK(c.return_count[i] == (r[14] >> 4));
    CHECK(c.classification[i] == r[16]);
    CHECK(std::lround(c.intensity[i] * 65535) == (r[12] | r[13] << 8));
    CHECK(std::lround(c.rgb[i][2] * 65535) == (r[34] | r[35] << 8));
  }
  // A byte changed inside a layer: the chunk no longer decodes to its layers' ends.
  std::string flipped = file;
  flipped[file.size() / 2] = static_cast<char>(flipped[file.size() / 2] ^ 0x5a);
  const std::string bad = dir.file("flipped.laz", flipped);
  CHECK(error_of(bad).find(bad + ": chunk ") == 0);
}
