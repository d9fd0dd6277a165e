// The point cloud readers' colours: text columns, PLY properties and LAS RGB, kept only when
// asked for.
#include <array>
#include <string>
#include <vector>

#include <doctest/doctest.h>

#include "cloud_files.hpp"

using namespace cloud_files;

using Colours = std::vector<std::array<float, 3>>;

// Colours are kept only when asked for (the renderer does, the extractor does not).
ReadOptions with_colours() {
  ReadOptions o;
  o.colours = true;
  return o;
}

TEST_CASE("read_cloud: colours of text, the first point deciding, 0..1 or 0..255") {
  TempDir dir("colours-text");
  PointCloud c =
      read_cloud(dir.file("a.xyz", "# a cloud\nX Y Z R G B\n1,2,3,255,0,0\n\n4 5 6 0 255 51\n"),
                 with_colours());
  check_points(c, {{1, 2, 3}, {4, 5, 6}}, 0);
  CHECK(c.rgb == Colours{{1, 0, 0}, {0, 1, 51 / 255.0f}});
  CHECK(read_cloud(dir.file("a2.xyz", "1,2,3,255,0,0\n")).rgb.empty());  // not asked for
  // Values up to 1 are taken as they are; beyond 0..1 they are clamped.
  c = read_cloud(dir.file("b.asc", "0 0 0 0.5 0.25 1\n1 1 1 -0.5 0 1 7\n"), with_colours());
  CHECK(c.rgb == Colours{{0.5f, 0.25f, 1}, {0, 0, 1}});
  // One value above 1 anywhere makes the whole file 0..255.
  c = read_cloud(dir.file("c.txt", "0 0 0 1 1 1\n1 1 1 2 0 0\n"), with_colours());
  CHECK(c.rgb == Colours{{1 / 255.0f, 1 / 255.0f, 1 / 255.0f}, {2 / 255.0f, 0, 0}});
  // No colours: three columns, or a first point without them, or a later point without them,
  // or a colour that is not finite.
  CHECK(read_cloud(dir.file("d.txt", "0 0 0\n1 1 1\r\n"), with_colours()).rgb.empty());
  CHECK(read_cloud(dir.file("e.xyz", "0 0 0 9\n1 1 1 1 1 1\n"), with_colours()).rgb.empty());
  c = read_cloud(dir.file("f.xyz", "0 0 0 1 1 1\n1 1 1\n2 2 2 1 1 1\n"), with_colours());
  CHECK(c.points.size() == 3);
  CHECK(c.rgb.empty());
  CHECK(read_cloud(dir.file("g.xyz", "0 0 0 1 nan 1\n"), with_colours()).rgb.empty());
  // A point dropped as invalid takes its colour with it.
  ReadOptions skip = with_colours();
  skip.skip_invalid = true;
  c = read_cloud(dir.file("h.xyz", "0 0 0 255 0 0\n0 nan 0 0 255 0\n1 1 1 0 0 255\n"), skip);
  CHECK(c.rgb == Colours{{1, 0, 0}, {0, 0, 1}});
}

TEST_CASE("read_cloud: colours of ply, integers scaled by their type's maximum, floats 0..1") {
  TempDir dir("colours-ply");
  PointCloud c = read_cloud(
      dir.file("f.ply",
               "ply\nformat ascii 1.0\ncomment test\nelement vertex 2\nproperty float x\n"
               "property float y\nproperty float z\nproperty uchar red\nproperty uchar green\n"
               "property uchar blue\nelement face 1\nproperty list uchar int vertex_indices\n"
               "end_header\n1 2 3 255 0 0\n-1 -2 -3.5 0 0 255\n3 0 1 1\n"),
      with_colours());
  check_points(c, {{1, 2, 3}, {-1, -2, -3.5}}, 0);
  CHECK(c.rgb == Colours{{1, 0, 0}, {0, 0, 1}});
  c = read_cloud(dir.file("s.ply",
                          "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                          "property float y\nproperty float z\nproperty ushort r\n"
                          "property float g\nproperty char diffuse_blue\nend_header\n"
                          "0 0 0 65535 2 -1\n"),
                 with_colours());
  CHECK(c.rgb == Colours{{1, 1, 0}});
  CHECK(read_cloud(dir.file("n.ply",
                            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\n"
                            "property float y\nproperty float z\nproperty uchar red\n"
                            "property uchar green\nend_header\n0 0 0 1 2\n"),
                   with_colours())
            .rgb.empty());

  std::string data =
      "ply\nformat binary_little_endian 1.0\nelement vertex 2\nproperty double x\n"
      "property double y\nproperty double z\nproperty uchar red\nproperty uchar green\n"
      "property uchar blue\nend_header\n";
  for (const auto& [p, rgb] :
       {std::pair{Vector3d(0.5, 1.5, 2.5), std::array<std::uint8_t, 3>{0, 255, 0}},
        std::pair{Vector3d(-1, 0, 1), std::array<std::uint8_t, 3>{255, 255, 255}}}) {
    for (int k = 0; k < 3; ++k) put(data, p[k]);
    for (std::uint8_t v : rgb) put(data, v);
  }
  c = read_cloud(dir.file("g.ply", data), with_colours());
  check_points(c, {{0.5, 1.5, 2.5}, {-1, 0, 1}}, 0);
  CHECK(c.rgb == Colours{{0, 1, 0}, {1, 1, 1}});
}

TEST_CASE("read_cloud: colours of las, 16-bit or 8-bit") {
  TempDir dir("colours-las");
  Las las;
  las.format = 2;
  las.record = 26;
  las.colour_at = 20;
  las.points = {{0, 0, 0}, {1000, 0, 0}};
  las.rgb = {{65535, 0, 0}, {0, 0, 13107}};
  CHECK(read_cloud(dir.file("a.las", las.bytes()), with_colours()).rgb ==
        Colours{{1, 0, 0}, {0, 0, 0.2f}});
  las.rgb = {{255, 0, 0}, {0, 0, 51}};
  CHECK(read_cloud(dir.file("b.las", las.bytes()), with_colours()).rgb ==
        Colours{{1, 0, 0}, {0, 0, 0.2f}});
  las.format = 0;
  las.record = 20;
  las.rgb.clear();
  CHECK(read_cloud(dir.file("c.las", las.bytes()), with_colours()).rgb.empty());
}
