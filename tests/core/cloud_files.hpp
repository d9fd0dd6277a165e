// Point-cloud files written by the core reader tests: a temporary folder, LAS and PLY
// files built in code, and checks of what was read.
#pragma once

#include <doctest/doctest.h>
#include <unistd.h>
#include <Eigen/Geometry>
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
#include "lsys/core/point_cloud.hpp"

namespace cloud_files {

namespace fs = std::filesystem;
using namespace lsys::core;
using Eigen::Vector3d;

struct TempDir {
  fs::path path;
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() /
             ("lsys-cloud-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
  std::string file(const std::string& name, const std::string& bytes) const {
    std::ofstream out(path / name, std::ios::binary);
    out << bytes;
    return (path / name).string();
  }
};

// The message of the CloudError reading `path` raises ("" when it reads).
inline std::string error_of(const std::string& path, const ReadOptions& options = {}) {
  try {
    read_cloud(path, options);
  } catch (const CloudError& e) {
    return e.what();
  }
  return "";
}

// The points of `c` back in file coordinates.
inline std::vector<Vector3d> file_points(const PointCloud& c) {
  std::vector<Vector3d> out;
  for (const Eigen::Vector3f& p : c.points) out.push_back(to_file_frame(c, p.cast<double>()));
  return out;
}

inline void check_points(const PointCloud& c, const std::vector<Vector3d>& expected,
                         double tolerance) {
  std::vector<Vector3d> got = file_points(c);
  REQUIRE(got.size() == expected.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    INFO("point " << i << ": " << got[i].transpose() << " expected " << expected[i].transpose());
    CHECK((got[i] - expected[i]).cwiseAbs().maxCoeff() <= tolerance);
  }
}

template <typename T>
inline void put(std::string& out, T value, bool big = false) {
  char b[sizeof value];
  std::memcpy(b, &value, sizeof value);
  if (big) std::reverse(b, b + sizeof value);
  out.append(b, sizeof value);
}

// A LAS file: the header of its version, then the records, each X Y Z and zeros to `record`.
struct Las {
  int minor = 2;
  std::uint8_t format = 0;
  std::uint16_t record = 20;
  Vector3d scale{0.001, 0.001, 0.001};
  Vector3d offset{0, 0, 0};
  std::vector<std::array<std::int32_t, 3>> points;
  std::optional<std::uint32_t> legacy;  // the 32-bit count; points.size() when unset
  std::optional<std::uint64_t> count;   // the 64-bit count (1.4); points.size() when unset
  std::size_t colour_at = 0;            // where rgb[i], when given, goes in record i
  std::vector<std::array<std::uint16_t, 3>> rgb;

  std::string bytes() const {
    const std::uint16_t header = minor >= 4 ? 375 : minor == 3 ? 235 : 227;
    std::string h(header, '\0');
    auto set = [&h](std::size_t at, auto value) {
      std::string b;
      put(b, value);
      h.replace(at, b.size(), b);
    };
    h.replace(0, 4, "LASF");
    set(24, std::uint8_t{1});
    set(25, static_cast<std::uint8_t>(minor));
    set(94, header);
    set(96, std::uint32_t{header});
    set(104, format);
    set(105, record);
    set(107, legacy.value_or(static_cast<std::uint32_t>(points.size())));
    for (int i = 0; i < 3; ++i) {
      set(131 + 8 * i, scale[i]);
      set(155 + 8 * i, offset[i]);
    }
    if (minor >= 4) set(247, count.value_or(points.size()));
    for (std::size_t i = 0; i < points.size(); ++i) {
      const auto& p = points[i];
      std::string r;
      for (std::int32_t v : p) put(r, v);
      r.resize(record, '\x7f');
      if (!rgb.empty()) {
        std::string c;
        for (std::uint16_t v : rgb[i]) put(c, v);
        r.replace(colour_at, c.size(), c);
      }
      h += r;
    }
    return h;
  }
};

// A PLY file with an element before the vertices, x y z among properties of other types,
// float and double, and a face element after them: the points (1.5, 2.25, 3), (-4, 5.5,
// 6.125), (7, 8, 9.5).
inline const std::vector<Vector3d> kPlyPoints = {{1.5, 2.25, 3}, {-4, 5.5, 6.125}, {7, 8, 9.5}};

inline std::string ply_header(const std::string& format, std::size_t vertices, bool face = true) {
  std::string h =
      "ply\nformat " + format +
      " 1.0\ncomment made by io_test\nelement camera 1\nproperty list uchar float view\n"
      "property int id\nelement vertex " +
      std::to_string(vertices) +
      "\nproperty float y\nproperty uchar intensity\nproperty double x\nproperty short s\n"
      "property float z\nproperty uint u\n";
  if (face) h += "element face 1\nproperty list uchar int vertex_indices\n";
  return h + "end_header\n";
}

inline std::string ply_binary(bool big, std::size_t vertices, std::size_t written,
                              bool face = true) {
  std::string s = ply_header(big ? "binary_big_endian" : "binary_little_endian", vertices, face);
  put(s, std::uint8_t{2});
  put(s, 0.5f, big);
  put(s, -0.5f, big);
  put(s, std::int32_t{7}, big);
  for (std::size_t i = 0; i < written; ++i) {
    const Vector3d& p = kPlyPoints[i % 3];
    put(s, static_cast<float>(p.y()), big);
    put(s, std::uint8_t{200}, big);
    put(s, p.x(), big);
    put(s, std::int16_t{-3}, big);
    put(s, static_cast<float>(p.z()), big);
    put(s, std::uint32_t{0xdeadbeef}, big);
  }
  if (face) {
    put(s, std::uint8_t{3});
    for (std::int32_t i = 0; i < 3; ++i) put(s, i, big);
  }
  return s;
}

// Where the binary vertices begin: after the header and the 13-byte camera row.
inline std::size_t body_start(const std::string& ply) {
  return ply.find("end_header\n") + 11 + 13;
}
constexpr std::size_t kPlyRow = 4 + 1 + 8 + 2 + 4 + 4;  // bytes of a binary vertex

}  // namespace cloud_files
