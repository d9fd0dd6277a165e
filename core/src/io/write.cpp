// write_cloud: a cloud in its file's frame as xyz text, binary PLY or LAS 1.2, through the
// atomic output file.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include <fmt/format.h>

#include "lsys/core/error.hpp"
#include "lsys/core/files.hpp"
#include "lsys/core/point_cloud.hpp"

namespace lsys::core {
namespace {

// LAS: coordinates stored to 0.1 mm, coarser (a power of ten) where the cloud spans more
// than a 32-bit integer holds at that step; points written a block at a time.
constexpr double kLasScale = 1e-4;
constexpr double kLasRange = 2e9;
constexpr std::size_t kLasHeader = 227, kLasRecord = 20, kLasRgbRecord = 26;
constexpr std::size_t kBlock = 1 << 16;

template <class T>
void put(std::string& b, T v) {
  std::array<char, sizeof(T)> bytes = std::bit_cast<std::array<char, sizeof(T)>>(v);
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes.begin(), bytes.end());
  b.append(bytes.data(), bytes.size());
}

std::uint16_t colour16(float v) {
  return static_cast<std::uint16_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 65535));
}
unsigned colour8(float v) {
  return static_cast<unsigned>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255));
}

void flush(std::FILE* f, std::string& b) {
  if (!b.empty() && std::fwrite(b.data(), 1, b.size(), f) != b.size())
    throw IoError("write failed");
  b.clear();
}

void write_xyz(const PointCloud& c, std::FILE* f) {
  const bool rgb = !c.rgb.empty();
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const Eigen::Vector3d p = to_file_frame(c, c.points[i].cast<double>());
    fmt::print(f, "{:.6f} {:.6f} {:.6f}", p.x(), p.y(), p.z());
    if (rgb)
      fmt::print(f, " {} {} {}", colour8(c.rgb[i][0]), colour8(c.rgb[i][1]), colour8(c.rgb[i][2]));
    std::fputc('\n', f);
  }
}

void write_ply(const PointCloud& c, std::FILE* f) {
  const bool rgb = !c.rgb.empty();
  fmt::print(f,
             "ply\nformat binary_little_endian 1.0\ncomment lsys convert\nelement vertex {}\n"
             "property double x\nproperty double y\nproperty double z\n{}end_header\n",
             c.points.size(),
             rgb ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "");
  std::string b;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const Eigen::Vector3d p = to_file_frame(c, c.points[i].cast<double>());
    for (int k = 0; k < 3; ++k) put(b, p[k]);
    for (int k = 0; k < 3 && rgb; ++k) put(b, static_cast<std::uint8_t>(colour8(c.rgb[i][k])));
    if (b.size() >= kBlock * 27) flush(f, b);
  }
  flush(f, b);
}

void write_las(const PointCloud& c, std::FILE* f) {
  const bool rgb = !c.rgb.empty();
  if (c.points.size() > 0xFFFFFFFFu) throw CloudError("more points than a LAS 1.2 file holds");
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
  for (const Eigen::Vector3f& q : c.points) {
    const Eigen::Vector3d p = to_file_frame(c, q.cast<double>());
    lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  }
  if (c.points.empty()) lo = hi = c.origin;
  const Eigen::Vector3d offset = c.origin;
  const double span =
      std::max((hi - offset).cwiseAbs().maxCoeff(), (lo - offset).cwiseAbs().maxCoeff());
  double scale = kLasScale;
  while (span / scale > kLasRange / 2) scale *= 10;
  std::string b;
  b += "LASF";
  b.append(20, '\0');                                // source id, encoding, project GUID
  b += '\x01', b += '\x02';                          // version 1.2
  b += fmt::format("{:<32}", "lsys").substr(0, 32);  // system identifier
  b += fmt::format("{:<32}", "lsys convert").substr(0, 32);
  put<std::uint16_t>(b, 1), put<std::uint16_t>(b, 2000);  // creation day and year
  put<std::uint16_t>(b, kLasHeader);
  put<std::uint32_t>(b, kLasHeader);  // no variable-length records
  put<std::uint32_t>(b, 0);
  b += static_cast<char>(rgb ? 2 : 0);
  put<std::uint16_t>(b, static_cast<std::uint16_t>(rgb ? kLasRgbRecord : kLasRecord));
  put<std::uint32_t>(b, static_cast<std::uint32_t>(c.points.size()));
  put<std::uint32_t>(b, static_cast<std::uint32_t>(c.points.size()));  // first returns
  for (int k = 0; k < 4; ++k) put<std::uint32_t>(b, 0);
  for (int k = 0; k < 3; ++k) put(b, scale);
  for (int k = 0; k < 3; ++k) put(b, offset[k]);
  for (int k = 0; k < 3; ++k) put(b, hi[k]), put(b, lo[k]);
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const Eigen::Vector3d p = to_file_frame(c, c.points[i].cast<double>());
    for (int k = 0; k < 3; ++k)
      put(b, static_cast<std::int32_t>(std::llround((p[k] - offset[k]) / scale)));
    put<std::uint16_t>(b, 0);  // intensity
    b += '\x09';               // return 1 of 1
    b.append(5, '\0');         // classification, scan angle, user data, point source
    for (int k = 0; k < 3 && rgb; ++k) put(b, colour16(c.rgb[i][k]));
    if (b.size() >= kBlock * kLasRgbRecord) flush(f, b);
  }
  flush(f, b);
}

}  // namespace

void write_cloud(const PointCloud& c, const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  std::function<void(std::FILE*)> write;
  if (ext == ".xyz")
    write = [&](std::FILE* f) { write_xyz(c, f); };
  else if (ext == ".ply")
    write = [&](std::FILE* f) { write_ply(c, f); };
  else if (ext == ".las")
    write = [&](std::FILE* f) { write_las(c, f); };
  else
    throw CloudError(fmt::format("{}: a cloud is written as .xyz, .ply or .las", path));
  write_atomically(path, write);
}

}  // namespace lsys::core
