// write_cloud: a cloud in its file's frame as xyz text, binary PLY, LAS 1.2 or LAZ, through
// the atomic output file.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <string>

#include <fmt/format.h>

#include "las.hpp"
#include "laz_write.hpp"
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

std::uint16_t unit16(float v) {
  return static_cast<std::uint16_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 65535));
}
unsigned unit8(float v) {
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
    if (rgb) fmt::print(f, " {} {} {}", unit8(c.rgb[i][0]), unit8(c.rgb[i][1]), unit8(c.rgb[i][2]));
    std::fputc('\n', f);
  }
}

void write_ply(const PointCloud& c, std::FILE* f) {
  const bool rgb = !c.rgb.empty(), intensity = !c.intensity.empty();
  const std::pair<const std::vector<std::uint8_t>*, const char*> bytes[3] = {
      {&c.return_number, "return_number"},
      {&c.return_count, "number_of_returns"},
      {&c.classification, "classification"}};
  std::string properties =
      rgb ? "property uchar red\nproperty uchar green\nproperty uchar blue\n" : "";
  if (intensity) properties += "property ushort intensity\n";
  for (const auto& [column, name] : bytes)
    if (!column->empty()) properties += fmt::format("property uchar {}\n", name);
  fmt::print(f,
             "ply\nformat binary_little_endian 1.0\ncomment lsys convert\nelement vertex {}\n"
             "property double x\nproperty double y\nproperty double z\n{}end_header\n",
             c.points.size(), properties);
  std::string b;
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const Eigen::Vector3d p = to_file_frame(c, c.points[i].cast<double>());
    for (int k = 0; k < 3; ++k) io::put_le(b, p[k]);
    for (int k = 0; k < 3 && rgb; ++k) io::put_le(b, static_cast<std::uint8_t>(unit8(c.rgb[i][k])));
    if (intensity) io::put_le(b, unit16(c.intensity[i]));
    for (const auto& [column, name] : bytes)
      if (!column->empty()) b += static_cast<char>((*column)[i]);
    if (b.size() >= kBlock * 32) flush(f, b);
  }
  flush(f, b);
}

// A LAS 1.2 file's frame: the records' scale and offset, the points' bounds.
struct LasFrame {
  double scale = kLasScale;
  Eigen::Vector3d offset, lo, hi;
  bool rgb = false;
  std::size_t record = kLasRecord;
};

LasFrame las_frame(const PointCloud& c) {
  if (c.points.size() > 0xFFFFFFFFu) throw CloudError("more points than a LAS 1.2 file holds");
  LasFrame l;
  l.rgb = !c.rgb.empty();
  l.record = l.rgb ? kLasRgbRecord : kLasRecord;
  l.offset = c.origin;
  l.lo = Eigen::Vector3d::Constant(INFINITY), l.hi = -l.lo;
  for (const Eigen::Vector3f& q : c.points) {
    const Eigen::Vector3d p = to_file_frame(c, q.cast<double>());
    l.lo = l.lo.cwiseMin(p), l.hi = l.hi.cwiseMax(p);
  }
  if (c.points.empty()) l.lo = l.hi = c.origin;
  const double span =
      std::max((l.hi - l.offset).cwiseAbs().maxCoeff(), (l.lo - l.offset).cwiseAbs().maxCoeff());
  while (span / l.scale > kLasRange / 2) l.scale *= 10;
  return l;
}

// The public header block; `compressed` marks the format byte as LASzip's, with the LASzip
// record of `vlr` bytes after the header.
std::string las_header(const PointCloud& c, const LasFrame& l, bool compressed, std::size_t vlr) {
  std::string b;
  b += "LASF";
  b.append(20, '\0');                  // source id, encoding, project GUID
  b += '\x01', b += '\x02';            // version 1.2
  b += fmt::format("{:<32}", "lsys");  // system identifier
  b += fmt::format("{:<32}", "lsys convert");
  io::put_le<std::uint16_t>(b, 1), io::put_le<std::uint16_t>(b, 2000);  // creation day and year
  io::put_le<std::uint16_t>(b, kLasHeader);
  io::put_le<std::uint32_t>(b, static_cast<std::uint32_t>(kLasHeader + vlr));
  io::put_le<std::uint32_t>(b, vlr > 0 ? 1 : 0);
  b += static_cast<char>((l.rgb ? 2 : 0) | (compressed ? 0x80 : 0));
  io::put_le<std::uint16_t>(b, static_cast<std::uint16_t>(l.record));
  io::put_le<std::uint32_t>(b, static_cast<std::uint32_t>(c.points.size()));
  io::put_le<std::uint32_t>(b, static_cast<std::uint32_t>(c.points.size()));  // first returns
  for (int k = 0; k < 4; ++k) io::put_le<std::uint32_t>(b, 0);
  for (int k = 0; k < 3; ++k) io::put_le(b, l.scale);
  for (int k = 0; k < 3; ++k) io::put_le(b, l.offset[k]);
  for (int k = 0; k < 3; ++k) io::put_le(b, l.hi[k]), io::put_le(b, l.lo[k]);
  return b;
}

// Point i's record, appended to `b`.
void add_record(const PointCloud& c, const LasFrame& l, std::size_t i, std::string& b) {
  const Eigen::Vector3d p = to_file_frame(c, c.points[i].cast<double>());
  for (int k = 0; k < 3; ++k)
    io::put_le(b, static_cast<std::int32_t>(std::llround((p[k] - l.offset[k]) / l.scale)));
  io::put_le<std::uint16_t>(b, c.intensity.empty() ? 0 : unit16(c.intensity[i]));
  const auto three_bits = [&](const std::vector<std::uint8_t>& v, unsigned otherwise) {
    return v.empty() ? otherwise : std::min<unsigned>(v[i], 7);
  };
  b += static_cast<char>(three_bits(c.return_number, 1) | three_bits(c.return_count, 1) << 3);
  b +=
      static_cast<char>(c.classification.empty() ? 0 : std::min<unsigned>(c.classification[i], 31));
  b.append(4, '\0');  // scan angle, user data, point source
  for (int k = 0; k < 3 && l.rgb; ++k) io::put_le(b, unit16(c.rgb[i][k]));
}

void write_las(const PointCloud& c, std::FILE* f) {
  const LasFrame l = las_frame(c);
  std::string b = las_header(c, l, false, 0);
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    add_record(c, l, i, b);
    if (b.size() >= kBlock * kLasRgbRecord) flush(f, b);
  }
  flush(f, b);
}

void write_laz(const PointCloud& c, std::FILE* f) {
  const LasFrame l = las_frame(c);
  std::string records;
  records.reserve(c.points.size() * l.record);
  for (std::size_t i = 0; i < c.points.size(); ++i) add_record(c, l, i, records);
  io::LazItems items;
  items.rgb = l.rgb;
  const std::string vlr = io::laszip_record(items);
  std::string b = las_header(c, l, true, vlr.size()) + vlr;
  b += io::laz_points(records, items, b.size());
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
  else if (ext == ".laz")
    write = [&](std::FILE* f) { write_laz(c, f); };
  else
    throw CloudError(fmt::format("{}: a cloud is written as .xyz, .ply, .las or .laz", path));
  write_atomically(path, write);
}

}  // namespace lsys::core
