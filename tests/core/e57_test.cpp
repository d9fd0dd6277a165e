// The E57 reader against files of the tests' own writer (tests/e57/e57_writer.hpp): points,
// poses, spherical coordinates, invalid points and colours as written, and every kind of
// damage refused with the page, scan or packet it lies in.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "../../core/src/io/e57_file.hpp"
#include "../../core/src/io/e57_xml.hpp"
#include "../e57/e57_writer.hpp"
#include "cloud_files.hpp"

using namespace cloud_files;

namespace {

using lsys::test::E57Scan;

// A scan of `n` points within `size` metres of the scanner, some of them invalid.
E57Scan scan_of(std::size_t n, double size, std::uint32_t seed, bool spherical) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-size, size);
  E57Scan s;
  s.spherical = spherical;
  for (std::size_t i = 0; i < n; ++i) {
    if (spherical) {
      s.points.push_back({std::abs(u(rng)) + 1, u(rng) / size * 3.1, u(rng) / size * 1.5});
    } else {
      s.points.push_back({u(rng), u(rng), u(rng) / 2});
    }
    s.invalid.push_back(i % 17 == 5 ? 2 : i % 23 == 7 ? 1 : 0);
  }
  return s;
}

// The points the writer's own arithmetic puts in the world, valid ones in file order.
std::vector<std::array<double, 3>> expected(const std::vector<E57Scan>& scans) {
  std::vector<std::array<double, 3>> out;
  for (const E57Scan& s : scans)
    for (std::size_t i = 0; i < s.points.size(); ++i)
      if (s.invalid.empty() || s.invalid[i] == 0) out.push_back(lsys::test::world(s, s.points[i]));
  return out;
}

double largest_error(const PointCloud& cloud, const std::vector<std::array<double, 3>>& truth) {
  double worst = 0;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const Eigen::Vector3d p = to_file_frame(cloud, cloud.points[i].cast<double>());
    for (int k = 0; k < 3; ++k) worst = std::max(worst, std::abs(p[k] - truth[i][k]));
  }
  return worst;
}

// A file of two scans: cartesian scaled integers turned 30 degrees about z and moved, and
// single-precision spherical points under an arbitrary rotation.
std::vector<E57Scan> two_scans() {
  E57Scan a = scan_of(700, 20, 1, false);
  a.rotation = {std::cos(M_PI / 12), 0, 0, std::sin(M_PI / 12)};
  a.translation = {431234.5, 5012345.25, 310.75};
  a.minimum = -30000, a.maximum = 30000;  // 16 bits a coordinate
  E57Scan b = scan_of(500, 15, 2, true);
  b.coding = E57Scan::Coding::Float32;
  b.rotation = {0.8, 0.1, -0.3, 0.5};  // normalised by the reader
  b.translation = {431240.0, 5012350.0, 312.0};
  b.stream_bytes = 44;
  return {a, b};
}

}  // namespace

TEST_CASE("crc32c: the check value of CRC-32C") {
  CHECK(lsys::core::io::crc32c("123456789") == 0xE3069283u);
  CHECK(lsys::core::io::crc32c("") == 0u);
  const std::string page(1020, '\x5a');
  CHECK(lsys::core::io::crc32c(page) == lsys::test::e57_crc(page.data(), page.size()));
}

TEST_CASE("read_cloud: E57 scans with poses, spherical points and invalid points") {
  TempDir dir("e57");
  const std::vector<E57Scan> scans = two_scans();
  const std::string path = dir.file("two.e57", lsys::test::e57_file(scans));
  const PointCloud cloud = read_cloud(path);
  const auto truth = expected(scans);
  REQUIRE(cloud.points.size() == truth.size());
  CHECK(truth.size() < 1200);  // the invalid points are passed over
  CHECK(largest_error(cloud, truth) < 1e-5);
  CHECK(cloud.origin.x() == std::round(truth[0][0]));

  SUBCASE("double precision, and 64-bit bounds") {
    std::vector<E57Scan> s = {scan_of(300, 5, 3, false), scan_of(200, 5, 4, false)};
    s[0].coding = E57Scan::Coding::Float64;
    s[1].minimum = -(1LL << 62), s[1].maximum = (1LL << 62);  // 63 bits, across words
    s[1].scale = 1e-6;
    const std::string p = dir.file("double.e57", lsys::test::e57_file(s));
    const PointCloud c = read_cloud(p);
    REQUIRE(c.points.size() == expected(s).size());
    CHECK(largest_error(c, expected(s)) < 1e-6);
  }
}

TEST_CASE("read_cloud: E57 string fields are read past, short and long") {
  TempDir dir("e57-strings");
  E57Scan s = scan_of(60, 4, 6, false);
  for (std::size_t i = 0; i < s.points.size(); ++i)
    s.notes.push_back(std::string(i % 7 == 3 ? 300 : i % 5, static_cast<char>('a' + i % 26)));
  s.stream_bytes = 50;  // the long notes span packets
  const std::vector<E57Scan> scans = {s};
  const PointCloud c = read_cloud(dir.file("notes.e57", lsys::test::e57_file(scans)));
  REQUIRE(c.points.size() == expected(scans).size());
  CHECK(largest_error(c, expected(scans)) < 1e-5);
}

TEST_CASE("parse_xml: E57's XML as expat reads it") {
  using lsys::core::io::parse_xml;
  const auto root = parse_xml(
      "<?xml version='1.0'?>\n<!-- a comment -->\n<e57Root type='Structure'>"
      "<a type=\"ScaledInteger\" scale=\"0.5\" offset=\"10\">7</a>"
      "<b type=\"String\"><![CDATA[x < y]]> &amp; z</b><c type=\"Float\"/></e57Root>",
      "t");
  CHECK(root.name == "e57Root");
  REQUIRE(root.children.size() == 3);
  CHECK(lsys::core::io::e57_number(root.children[0], "t") == 13.5);
  CHECK(root.children[1].text == "x < y & z");
  CHECK(lsys::core::io::e57_number(root.children[2], "t") == 0);
  CHECK(root.children[2].line == 3);
  const auto message = [](const std::string& xml) {
    try {
      parse_xml(xml, "t");
    } catch (const CloudError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(message("<a>\n<b></a>") == "t: XML line 2, column 6: mismatched tag");
  std::string deep;
  for (int i = 0; i < 100; ++i) deep += "<a>";
  CHECK(message(deep).find("t: XML line 1, column") == 0);
  CHECK(message(deep).find("elements nest deeper than 64") != std::string::npos);
  const auto word = parse_xml("<a type='Float'>1e</a>", "t");
  CHECK_THROWS_WITH_AS(lsys::core::io::e57_number(word, "t"),
                       "t: element <a> (XML line 1): value '1e' is not a number", CloudError);
}

TEST_CASE(
    "read_cloud: E57 colours and intensity by their limits, and a point whose colour is "
    "invalid") {
  TempDir dir("e57-colour");
  E57Scan s = scan_of(90, 3, 5, false);
  for (std::size_t i = 0; i < s.points.size(); ++i)
    s.rgb.push_back({static_cast<int>(i % 256), 255, static_cast<int>(3 * i % 256)});
  ReadOptions colours;
  colours.colours = true;
  const PointCloud cloud = read_cloud(dir.file("rgb.e57", lsys::test::e57_file({s})), colours);
  REQUIRE(cloud.rgb.size() == cloud.points.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (s.invalid[i] != 0) continue;
    CHECK(cloud.rgb[k][0] == doctest::Approx(s.rgb[i][0] / 255.0));
    CHECK(cloud.rgb[k][1] == 1.0f);
    CHECK(cloud.rgb[k][2] == doctest::Approx(s.rgb[i][2] / 255.0));
    ++k;
  }
  s.intensity.clear();
  for (std::size_t i = 0; i < s.points.size(); ++i) s.intensity.push_back(static_cast<int>(45 * i));
  ReadOptions all = colours;
  all.attributes = true;
  const PointCloud lit = read_cloud(dir.file("intensity.e57", lsys::test::e57_file({s})), all);
  REQUIRE(lit.intensity.size() == lit.points.size());
  k = 0;
  for (std::size_t i = 0; i < s.points.size(); ++i) {
    if (s.invalid[i] != 0) continue;
    // Scaled by the limits, 0 to 2047.5, and clamped: the field's bounds are 0 to 4095.
    CHECK(lit.intensity[k++] ==
          doctest::Approx(std::min(1.0, 45.0 * static_cast<double>(i) / 2047.5)));
  }
  CHECK(lit.classification.empty());
  s.colour_invalid.assign(s.points.size(), 0);
  s.colour_invalid[40] = 1;
  const PointCloud some = read_cloud(dir.file("some.e57", lsys::test::e57_file({s})), colours);
  CHECK(some.points.size() == cloud.points.size());
  CHECK(some.rgb.empty());  // as for every format: colours only when every point has one
}

TEST_CASE("read_cloud: damaged E57 files name the page, scan or packet") {
  TempDir dir("e57-bad");
  const std::vector<E57Scan> scans = two_scans();
  const std::string good = lsys::test::e57_file(scans);

  std::string flipped = good;
  flipped[3 * 1024 + 100] ^= 0x10;
  const std::string f = dir.file("flipped.e57", flipped);
  CHECK(error_of(f).find(f + ": page 4 (bytes 3072 to 4095): checksum mismatch") == 0);

  const std::string cut = dir.file("cut.e57", good.substr(0, good.size() - 1024));
  CHECK(error_of(cut).find(cut + ": header: the header says the file is") == 0);
  CHECK(error_of(cut).find("(cut short?)") != std::string::npos);

  std::vector<E57Scan> lying = scans;
  lying[1].record_count = 501;
  const std::string l = dir.file("lying.e57", lsys::test::e57_file(lying));
  CHECK(error_of(l) == l + ": scan 2: its packets end after 500 of its 501 records");

  lsys::test::E57Logical bad_xml = lsys::test::e57_logical(scans);
  bad_xml.bytes[bad_xml.xml_at + 60] = '<';
  const std::string x = dir.file("xml.e57", lsys::test::e57_paged(bad_xml.bytes));
  CHECK(error_of(x).find(x + ": the XML section: XML line 2, column") == 0);

  // A raw value past its field's maximum: the prototype narrowed after the points were coded.
  lsys::test::E57Logical n = lsys::test::e57_logical(scans);
  const std::string wide = "maximum=\"30000\"", tight = "maximum=\"19000\"";
  for (std::size_t at = n.bytes.find(wide); at != std::string::npos; at = n.bytes.find(wide))
    n.bytes.replace(at, wide.size(), tight);
  const std::string v = dir.file("bounds.e57", lsys::test::e57_paged(n.bytes));
  CHECK(error_of(v).find(v + ": scan 1: record ") == 0);
  CHECK(error_of(v).find("lies beyond its bounds -30000 to 19000") != std::string::npos);

  // A data packet that says it carries one bytestream fewer than the prototype's fields.
  lsys::test::E57Logical p = lsys::test::e57_logical(scans);
  // Scan 1's section starts after the 48-byte header; its first data packet after the
  // section's 32-byte header.
  REQUIRE(p.bytes[48 + 32] == '\x01');
  p.bytes[48 + 32 + 4] = static_cast<char>(p.bytes[48 + 32 + 4] - 1);
  const std::string q = dir.file("streams.e57", lsys::test::e57_paged(p.bytes));
  CHECK(error_of(q).find(q + ": scan 1: the packet at byte 80 carries 4 bytestreams; the "
                             "prototype has 5 fields") == 0);
}
