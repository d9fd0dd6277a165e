// Intensity, returns and classification: read from LAS (both record layouts) and PLY when
// asked, dropped when a point lacks them, and kept through write_cloud's PLY and LAS.
#include <doctest/doctest.h>

#include "cloud_files.hpp"

using namespace cloud_files;

namespace {

ReadOptions with_attributes() {
  ReadOptions o;
  o.attributes = true;
  return o;
}

// A LAS file of 40 points whose records carry intensity 1000 i + 7, return i % 3 + 1 of 3,
// class i % 5 + 2; `format` 1 (LAS 1.2 layout) or 6 (LAS 1.4: four-bit returns, a class byte).
std::string las_with_attributes(std::uint8_t format) {
  Las las;
  las.format = format;
  las.minor = format >= 6 ? 4 : 2;
  las.record = format >= 6 ? 30 : 28;
  for (int i = 0; i < 40; ++i) las.points.push_back({i * 10, i * 20, i * 5});
  std::string b = las.bytes();
  const std::size_t header = las.minor >= 4 ? 375 : 227;
  for (std::size_t i = 0; i < 40; ++i) {
    char* r = b.data() + header + i * las.record;
    const auto intensity = static_cast<std::uint16_t>(1000 * i + 7);
    std::memcpy(r + 12, &intensity, 2);
    const auto number = static_cast<unsigned>(i % 3 + 1);
    r[14] = static_cast<char>(format >= 6 ? number | 3 << 4 : number | 3 << 3);
    if (format >= 6) {
      r[15] = 0;
      r[16] = static_cast<char>(i % 5 + 2);
    } else {
      r[15] = static_cast<char>(i % 5 + 2);
    }
  }
  return b;
}

void check_attributes(const PointCloud& c) {
  REQUIRE(c.intensity.size() == 40);
  REQUIRE(c.return_number.size() == 40);
  REQUIRE(c.return_count.size() == 40);
  REQUIRE(c.classification.size() == 40);
  for (std::size_t i = 0; i < 40; ++i) {
    CHECK(std::lround(c.intensity[i] * 65535) == static_cast<long>(1000 * i + 7));
    CHECK(c.return_number[i] == i % 3 + 1);
    CHECK(c.return_count[i] == 3);
    CHECK(c.classification[i] == i % 5 + 2);
  }
}

}  // namespace

TEST_CASE("read_cloud: LAS intensity, returns and classes, both record layouts") {
  TempDir dir("attributes");
  for (const std::uint8_t format : {std::uint8_t{1}, std::uint8_t{6}}) {
    CAPTURE(format);
    const std::string path = dir.file("a.las", las_with_attributes(format));
    check_attributes(read_cloud(path, with_attributes()));
    const PointCloud plain = read_cloud(path);
    CHECK(plain.intensity.empty());
    CHECK(plain.classification.empty());
  }
}

TEST_CASE("write_cloud: PLY and LAS keep the attributes they were read with") {
  TempDir dir("attributes-write");
  const PointCloud c = read_cloud(dir.file("a.las", las_with_attributes(1)), with_attributes());
  for (const char* out : {"b.ply", "b.las", "b.laz"}) {
    CAPTURE(out);
    const std::string path = (dir.path / out).string();
    write_cloud(c, path);
    check_attributes(read_cloud(path, with_attributes()));
  }
}

TEST_CASE("read_cloud: PLY intensity by its type, and a point without one drops them") {
  TempDir dir("attributes-ply");
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nproperty uchar intensity\nproperty uchar classification\nend_header\n";
  const PointCloud c = read_cloud(
      dir.file("a.ply", header + "0 0 0 255 2\n1 0 0 51 5\n2 0 0 0 6\n"), with_attributes());
  REQUIRE(c.intensity.size() == 3);
  CHECK(c.intensity[0] == 1.0f);
  CHECK(c.intensity[1] == doctest::Approx(0.2));
  CHECK(c.classification == std::vector<std::uint8_t>{2, 5, 6});
  CHECK(c.return_number.empty());
  const std::string floats =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\n"
      "property float z\nproperty float scalar_intensity\nend_header\n";
  const PointCloud f =
      read_cloud(dir.file("f.ply", floats + "0 0 0 0.25\n1 0 0 nan\n"), with_attributes());
  CHECK(f.points.size() == 2);
  CHECK(f.intensity.empty());
}

TEST_CASE("read_cloud: PTS and PTX intensity columns") {
  TempDir dir("attributes-text");
  // PTS intensities run from -2048 to 2047; the second block's point has none, which drops
  // them all.
  const std::string pts = dir.file("a.pts", "3\n1 2 3 -2048\n4 5 6 2047\n7 8 9 -0.5\n");
  const PointCloud p = read_cloud(pts, with_attributes());
  REQUIRE(p.intensity.size() == 3);
  CHECK(p.intensity[0] == 0.0f);
  CHECK(p.intensity[1] == 1.0f);
  CHECK(p.intensity[2] == doctest::Approx(2047.5 / 4095));
  CHECK(read_cloud(dir.file("b.pts", "2\n1 2 3 5\n4 5 6\n"), with_attributes()).intensity.empty());
  // PTX: 0 to 1 as they are; the no-return point (0 0 0) is left out with its intensity.
  const std::string header =
      "3\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n";
  const PointCloud x = read_cloud(dir.file("a.ptx", header + "1 1 1 0.25\n0 0 0 0.5\n2 2 2 0.75\n"),
                                  with_attributes());
  CHECK(x.intensity == std::vector<float>{0.25f, 0.75f});
}
