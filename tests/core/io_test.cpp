// The point cloud readers: every format on files written here (text, PTS, PTX, PLY in three
// encodings, LAS 1.2 to 1.4), the malformed ones with the line or point their message must
// name, the refused formats and the up-axis turns (colours: colour_test.cpp).
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <Eigen/Geometry>

#include "cloud_files.hpp"
#include "lsys/core/point_cloud.hpp"

using namespace cloud_files;

TEST_CASE("read_cloud: xyz with comments, a header line, commas, semicolons, extra columns") {
  TempDir dir("xyz");
  const std::string text =
      "# scanned in 2024\n"
      "X,Y,Z,R,G,B\n"
      "10.5,20.25,3.0,255,0,0\r\n"
      "11.5, 21.25 , 4.0 ,1,2,3\n"
      "\n"
      "  // a comment\n"
      "12.5;22.25;5.0\n"
      "13.5\t23.25\t6.0\textra text\n"
      "+14.5 -1e1 7";  // no newline at the end
  const std::vector<Vector3d> expected = {
      {10.5, 20.25, 3}, {11.5, 21.25, 4}, {12.5, 22.25, 5}, {13.5, 23.25, 6}, {14.5, -10, 7}};
  for (const char* name : {"a.xyz", "a.TXT", "a.csv", "a.Asc"}) {
    CAPTURE(name);
    PointCloud c = read_cloud(dir.file(name, text));
    CHECK(c.up == Up::Z);
    CHECK(c.skipped == 0);
    CHECK(c.origin == Vector3d(11, 20, 3));  // the first point, rounded to a metre
    CHECK(c.points[0] == Eigen::Vector3f(-0.5f, 0.25f, 0));
    check_points(c, expected, 1e-6);
  }
  // An empty file holds no points, which is not the reader's error; text with no x y z line
  // in it (a README, say) is not a cloud.
  CHECK(read_cloud(dir.file("e.xyz", "")).points.empty());
  CHECK(read_cloud(dir.file("c.xyz", "# nothing\n\n")).points.empty());
  const std::string header = dir.file("h.xyz", "x y z\n# nothing\nsome text\n");
  CHECK(error_of(header) == header +
                                ": no line of x y z numbers in 3 lines of text (the first: "
                                "'x y z')");
}

TEST_CASE("read_cloud: binary bytes, far coordinates and the point limit") {
  TempDir dir("xyz-limits");
  const std::string binary = dir.file("b.xyz", std::string("\x7f"
                                                           "ELF\x02\x01\x00\x00\n",
                                                           9));
  CHECK(error_of(binary) == binary +
                                ":1: a control byte: this is a binary file, not an x y z "
                                "text table");
  // A float keeps no precision (and may overflow) that far from the origin.
  const std::string far = dir.file("f.xyz", "0 0 0\n1 2 3\n0 -2e7 0\n");
  CHECK(error_of(far) == far +
                             ":3: coordinate lies more than 1e7 from the cloud's origin (the "
                             "first point, or the LAS offset)");
  ReadOptions skip;
  skip.skip_invalid = true;
  CHECK(read_cloud(far, skip).skipped == 1);
  ReadOptions few;
  few.max_points = 2;
  few.skip_invalid = true;
  CHECK(read_cloud(far, few).points.size() == 2);
  const std::string more = dir.file("m.xyz", "0 0 0\n1 2 3\n4 5 6\n");
  CHECK_THROWS_WITH_AS(read_cloud(more, few), (more + ":3: more than 2 points, the limit").c_str(),
                       CloudError);
  CHECK(default_max_points() > 1000000);
}

TEST_CASE("read_cloud: xyz errors name the line") {
  TempDir dir("xyz-errors");
  const std::string middle = dir.file("m.xyz", "x y z\n1 2 3\n4 5 6\nx y z\n7 8 9\n");
  CHECK(error_of(middle) == middle + ":4: expected x y z, found 'x y z'");
  const std::string two = dir.file("t.xyz", "1 2 3\n\n1 2\n");
  CHECK(error_of(two) == two + ":3: expected x y z, found 2 numbers");
  CHECK(error_of(dir.file("u.xyz", "1 2 3\n4 5 6abc\n")).find(":2: expected x y z") !=
        std::string::npos);
  CHECK(error_of(dir.file("s.xyz", "1 2 3\n4,,6\n")).find(":2: expected x y z") !=
        std::string::npos);

  const std::string nan = dir.file("n.xyz", "x y z\n1 2 3\n4 nan 6\n7 8 inf\n1e999 0 0\n9 9 9\n");
  CHECK(error_of(nan) == nan + ":3: coordinate is not finite");
  ReadOptions skip;
  skip.skip_invalid = true;
  PointCloud c = read_cloud(nan, skip);
  CHECK(c.skipped == 3);
  check_points(c, {{1, 2, 3}, {9, 9, 9}}, 0);
  // The origin comes from the first valid point.
  c = read_cloud(dir.file("n2.xyz", "NaN 0 0\n5.4 6.6 7\n"), skip);
  CHECK(c.skipped == 1);
  CHECK(c.origin == Vector3d(5, 7, 7));
}

TEST_CASE("read_cloud: pts counts, blocks and counts that lie") {
  TempDir dir("pts");
  PointCloud c = read_cloud(dir.file("a.pts",
                                     "3\n1 2 3 -120 255 0 0\n4 5 6 10 0 255 0\n7 8 9 0 0 0 255\n"
                                     "1\n10 11 12\n\n"));
  check_points(c, {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}, {10, 11, 12}}, 0);

  const std::string fewer = dir.file("f.pts", "3\n1 2 3\n4 5 6\n");
  CHECK(error_of(fewer) ==
        fewer + ":3: the file ends after 2 of the 3 points that line 1 announces");
  const std::string more = dir.file("m.pts", "2\n1 2 3\n4 5 6\n7 8 9\n");
  CHECK(error_of(more) == more + ":4: more points than the 2 that line 1 announces");
  const std::string none = dir.file("n.pts", "1 2 3\n");
  CHECK(error_of(none).find(none + ":1: expected the point count") == 0);
  const std::string bad = dir.file("b.pts", "2\n1 2 3\n4 5\n");
  CHECK(error_of(bad).find(bad + ":3: expected point 2 of 2") == 0);
  const std::string nan = dir.file("x.pts", "2\n1 2 3\n4 -nan 6\n");
  CHECK(error_of(nan) == nan + ":3: coordinate is not finite");
}

TEST_CASE("read_cloud: ptx applies each scan's matrix and drops the missing returns") {
  TempDir dir("ptx");
  // Scan 1: 2 x 2, the matrix turns 90 degrees about z and moves by (10, 20, 30): a row
  // [x y z 1] times it is (10 - y, 20 + x, 30 + z). Scan 2: 1 x 1, identity.
  const std::string scans =
      "2\n2\n"
      "0 0 0\n1 0 0\n0 1 0\n0 0 1\n"
      "0 1 0 0\n-1 0 0 0\n0 0 1 0\n10 20 30 1\n"
      "1 2 3 0.5 10 20 30\n"
      "0 0 0 0.5\n"
      "-1 0.5 2 0.1\n"
      "0 0 1 0.7\n"
      "1\n1\n5 5 5\n1 0 0\n0 1 0\n0 0 1\n1 0 0 0\n0 1 0 0\n0 0 1 0\n0 0 0 1\n"
      "4 5 6 0.2\n";
  PointCloud c = read_cloud(dir.file("a.ptx", scans));
  check_points(c, {{8, 21, 33}, {9.5, 19, 32}, {10, 20, 31}, {4, 5, 6}}, 1e-6);

  const std::string truncated = dir.file("t.ptx", scans.substr(0, scans.find("0 0 1 0.7")));
  CHECK(error_of(truncated) == truncated + ":13: the file ends after 3 of the 4 points of scan 1");
  const std::string header = dir.file("h.ptx", "2\n2\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n0 1 0 0\n");
  CHECK(error_of(header) == header + ":7: the file ends in the header of scan 1");
  const std::string short_row = dir.file("r.ptx", "1\n1\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n1 0 0\n");
  CHECK(error_of(short_row).find(short_row + ":7: expected a row of the transformation matrix") ==
        0);
  const std::string bad_point = dir.file("p.ptx", scans.substr(0, scans.find("-1 0.5")) + "x\n");
  CHECK(error_of(bad_point).find(bad_point + ":13: expected point 3 of 4 of scan 1") == 0);
}

TEST_CASE("read_cloud: ply ascii, binary little and big endian") {
  TempDir dir("ply");
  const std::string ascii = ply_header("ascii", 3) +
                            "2 0.5 -0.5 7\n"
                            "2.25 200 1.5 -3 3 9\n"
                            "5.5 200 -4.0 -3 6.125 9\n"
                            "8 200 7 -3 9.5 9\n"
                            "3 0 1 2\n";
  check_points(read_cloud(dir.file("a.ply", ascii)), kPlyPoints, 1e-6);
  check_points(read_cloud(dir.file("le.ply", ply_binary(false, 3, 3))), kPlyPoints, 1e-6);
  check_points(read_cloud(dir.file("be.PLY", ply_binary(true, 3, 3))), kPlyPoints, 1e-6);
  CHECK(read_cloud(dir.file("z.ply", ply_binary(false, 0, 0))).points.empty());
}

TEST_CASE("read_cloud: malformed ply") {
  TempDir dir("ply-errors");
  const std::string good = ply_binary(false, 3, 3);
  auto with = [&](const std::string& name, const std::string& from, const std::string& to) {
    std::string s = good;
    s.replace(s.find(from), from.size(), to);
    return dir.file(name, s);
  };
  std::string f = with("magic.ply", "ply\n", "plx\n");
  CHECK(error_of(f) == f + ": header: not a PLY file (the first line is not 'ply')");
  f = with("format.ply", "format binary_little_endian 1.0\n", "");
  CHECK(error_of(f) == f + ": header: no 'format' line");
  f = with("noz.ply", "property float z\n", "property float w\n");
  CHECK(error_of(f) == f + ": header: the vertex element has no 'z' property");
  f = with("type.ply", "property short s", "property shrt s");
  CHECK(error_of(f) == f + ": header: line 11: unknown property type 'shrt'");
  f = dir.file("header.ply", good.substr(0, good.find("end_header")));
  CHECK(error_of(f) == f + ": header: the file ends before 'end_header'");

  // The file ends inside point 3.
  const std::string bare = ply_binary(false, 3, 3, false);
  f = dir.file("body.ply", bare.substr(0, body_start(bare) + 2 * kPlyRow + 5));
  CHECK(error_of(f) == f + ": point 3: the file ends at point 3 of 3");
  f = dir.file("lie.ply", ply_binary(false, 4, 3));  // the face row is too short for point 4
  CHECK(error_of(f) == f + ": point 4: the file ends at point 4 of 4");
  f = dir.file("more.ply", ply_binary(false, 2, 3, false));
  CHECK(error_of(f) == f + ": point 3: the file holds more than the 2 points the header announces");
  f = dir.file("more.be.ply", ply_binary(true, 2, 3, false));
  CHECK(error_of(f).find(": point 3: the file holds more than the 2 points") != std::string::npos);

  const std::string ascii = ply_header("ascii", 3, false) + "2 0.5 -0.5 7\n2.25 200 1.5 -3 3 9\n";
  f = dir.file("short.ply", ascii + "5.5 200 -4.0 -3 6.125 9\n8 200 7\n");
  CHECK(error_of(f) == f + ": point 3: the file ends at point 3 of 3");
  f = dir.file("extra.ply", ascii + "5.5 200 -4.0 -3 6.125 9\n8 200 7 -3 9.5 9\n1 2 3 4 5 6\n");
  CHECK(error_of(f).find(": point 4: the file holds more than the 3 points") != std::string::npos);
  f = dir.file("nan.ply", ascii + "nan 200 -4.0 -3 6.125 9\n8 200 7 -3 9.5 9\n");
  CHECK(error_of(f) == f + ": point 2: coordinate is not finite");
  ReadOptions skip;
  skip.skip_invalid = true;
  PointCloud c = read_cloud(f, skip);
  CHECK(c.skipped == 1);
  check_points(c, {kPlyPoints[0], kPlyPoints[2]}, 1e-6);
  f = dir.file("word.ply", ascii + "5.5 200 four -3 6.125 9\n8 200 7 -3 9.5 9\n");
  CHECK(error_of(f) == f + ": point 2: 'four' is not a number");

  std::string binary_nan = ply_binary(true, 3, 3);
  std::string nan_bytes;
  put(nan_bytes, std::numeric_limits<double>::quiet_NaN(), true);
  binary_nan.replace(body_start(binary_nan) + kPlyRow + 5, 8, nan_bytes);  // x of point 2
  f = dir.file("nan-be.ply", binary_nan);
  CHECK(error_of(f) == f + ": point 2: coordinate is not finite");
}

TEST_CASE("read_cloud: las 1.2 to 1.4, formats 0 3 6 7, extra bytes, UTM offsets") {
  TempDir dir("las");
  const std::vector<std::array<std::int32_t, 3>> ints = {
      {123, 456, 250000}, {-5000, 0, 251500}, {2000000, -3000000, 0}};
  const Vector3d offset(500000, 5200000, 0);
  std::vector<Vector3d> expected;
  for (const auto& i : ints) expected.push_back(offset + 0.001 * Vector3d(i[0], i[1], i[2]));
  struct Case {
    int minor;
    std::uint8_t format;
    std::uint16_t record;
  };
  for (Case k : {Case{2, 0, 20}, Case{3, 3, 34}, Case{4, 6, 30}, Case{4, 7, 36 + 4}}) {
    CAPTURE(k.minor);
    CAPTURE(int{k.format});
    Las las;
    las.minor = k.minor;
    las.format = k.format;
    las.record = k.record;
    las.offset = offset;
    las.points = ints;
    if (k.minor >= 4) las.legacy = 0;
    PointCloud c = read_cloud(dir.file("a.las", las.bytes()));
    CHECK(c.origin == offset);
    check_points(c, expected, 1e-3);
    CHECK(std::abs(to_file_frame(c, c.points[0].cast<double>()).x() - 500000.123) < 1e-3);
  }
  // An offset of 0 with UTM coordinates: the origin moves to the points, keeping millimetres.
  Las zero;
  zero.scale = Vector3d(0.01, 0.01, 0.01);
  zero.points = {{50000012, 520000034, 25000}, {50000112, 520000000, 25100}};
  PointCloud c = read_cloud(dir.file("zero.las", zero.bytes()));
  CHECK(c.origin == Vector3d(500000, 5200000, 250));
  check_points(c, {{500000.12, 5200000.34, 250}, {500001.12, 5200000, 251}}, 1e-3);
  // A 1.4 file whose legacy count agrees with the 64-bit one.
  Las agree;
  agree.minor = 4;
  agree.format = 1;
  agree.record = 28;
  agree.points = ints;
  CHECK(read_cloud(dir.file("agree.las", agree.bytes())).points.size() == 3);
  CHECK(read_cloud(dir.file("empty.las", Las{}.bytes())).points.empty());
}

TEST_CASE("read_cloud: malformed las") {
  TempDir dir("las-errors");
  Las las;
  las.points = {{1, 2, 3}, {4, 5, 6}, {7, 8, 9}};
  const std::string good = las.bytes();
  auto file = [&](const std::string& name, const std::string& bytes) {
    return dir.file(name, bytes);
  };
  std::string f = file("header.las", good.substr(0, 100));
  CHECK(error_of(f) == f + ": header: the file ends inside the header (100 bytes)");
  f = file("sig.las", "LASX" + good.substr(4));
  CHECK(error_of(f).find(f + ": header: not a LAS file") == 0);
  f = file("body.las", good.substr(0, good.size() - 5));
  CHECK(error_of(f) == f + ": point 3: the file ends at point 3 of 3");
  Las lie = las;
  lie.legacy = 5;
  f = file("lie.las", lie.bytes());
  CHECK(error_of(f) == f + ": point 4: the file ends at point 4 of 5");
  lie.legacy = 2;
  f = file("more.las", lie.bytes());
  CHECK(error_of(f) == f + ": header: the header says 2 points but the file holds 3");
  Las v14 = las;
  v14.minor = 4;
  v14.legacy = 3;
  v14.count = 2;
  f = file("v14.las", v14.bytes());
  CHECK(error_of(f).find("the legacy point count 3 disagrees with the 64-bit count 2") !=
        std::string::npos);
  v14.legacy = 0;
  v14.count = 4;
  f = file("v14b.las", v14.bytes());
  CHECK(error_of(f) == f + ": point 4: the file ends at point 4 of 4");
  Las laz = las;
  laz.format = 0x83;
  laz.record = 34;
  f = file("laz.las", laz.bytes());
  CHECK(error_of(f) == f + ": header: the points are compressed but there is no LASzip record");
  Las small = las;
  small.format = 3;
  f = file("record.las", small.bytes());
  CHECK(error_of(f).find("point format 3 records have at least 34 bytes, the header says 20") !=
        std::string::npos);
  Las scale = las;
  scale.scale.y() = 0;
  CHECK(error_of(file("scale.las", scale.bytes())).find("bad scale 0") != std::string::npos);
}

TEST_CASE("read_cloud: refused formats and files that cannot be opened") {
  TempDir dir("refused");
  const std::string laz = dir.file("a.LAZ", "LASF");
  CHECK(error_of(laz) == laz + ": header: the file ends inside the header (4 bytes)");
  const std::string e57 = dir.file("a.e57", "ASTM-E57");
  CHECK(error_of(e57) == e57 + ": header: the file ends inside its 48-byte header (8 bytes)");
  const std::string obj = dir.file("a.obj", "v 1 2 3\n");
  const std::string message = error_of(obj);
  CHECK(message.find(obj + ": unknown point cloud extension '.obj'") == 0);
  for (const char* ext : {".xyz", ".pts", ".ptx", ".ply", ".las"}) {
    CHECK(message.find(ext) != std::string::npos);
  }
  const std::string missing = (dir.path / "missing.xyz").string();
  CHECK(error_of(missing).find(missing + ": cannot open") == 0);
  fs::create_directories(dir.path / "folder.ply");
  CHECK(error_of((dir.path / "folder.ply").string()).find(": cannot open") != std::string::npos);
}

TEST_CASE("read_cloud: up Y and up X turn the file's up axis to +Z, properly and reversibly") {
  TempDir dir("up");
  // The origin, then a step of one along the file's x, y and z.
  const std::string path = dir.file("u.xyz", "10 20 30\n11 20 30\n10 21 30\n10 20 31\n");
  for (Up up : {Up::X, Up::Y, Up::Z}) {
    CAPTURE(static_cast<int>(up));
    ReadOptions o;
    o.up = up;
    PointCloud c = read_cloud(path, o);
    CHECK(c.up == up);
    CHECK(c.origin == Vector3d(10, 20, 30));  // the origin stays in file coordinates
    REQUIRE(c.points.size() == 4);
    const Eigen::Vector3f ex = c.points[1] - c.points[0], ey = c.points[2] - c.points[0],
                          ez = c.points[3] - c.points[0];
    const Eigen::Vector3f file_up = up == Up::X ? ex : up == Up::Y ? ey : ez;
    CHECK(file_up == Eigen::Vector3f(0, 0, 1));
    CHECK(ex.cross(ey) == ez);  // a rotation, not a mirror
    check_points(c, {{10, 20, 30}, {11, 20, 30}, {10, 21, 30}, {10, 20, 31}}, 0);
    const Vector3d p(0.3, -1.2, 2.5);
    CHECK((to_file_frame(c, from_file_frame(c, p)) - p).norm() < 1e-12);
    CHECK((from_file_frame(c, to_file_frame(c, p)) - p).norm() < 1e-12);
  }
  ReadOptions y;
  y.up = Up::Y;
  PointCloud c = read_cloud(path, y);
  CHECK(c.points[1] == Eigen::Vector3f(1, 0, 0));   // x stays
  CHECK(c.points[3] == Eigen::Vector3f(0, -1, 0));  // z turns to -y
  ReadOptions x;
  x.up = Up::X;
  c = read_cloud(path, x);
  CHECK(c.points[2] == Eigen::Vector3f(0, 1, 0));   // y stays
  CHECK(c.points[3] == Eigen::Vector3f(-1, 0, 0));  // z turns to -x
}
