// Cloud reading throughput: writes a cloud of N points (10 M by default) as XYZ text, binary
// PLY, LAS 1.2, LAZ (point format 0, and LAS 1.4's format 6 in layered chunks) and E57 into the
// temporary folder, reads each back with read_cloud and removes it.
//
// Usage: read_bench [MILLION_POINTS]
// Prints, per format, the file size, the seconds, M points/s and the peak growth of the
// resident memory while reading, against the 12 bytes a point of the result holds.
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include <fmt/format.h>

#include "../tests/e57/e57_writer.hpp"
#include "las.hpp"
#include "laz_write.hpp"
#include "lsys/core/point_cloud.hpp"

namespace {

// Kilobytes of a /proc/self/status field (VmRSS, VmHWM).
long status_kb(const std::string& field) {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind(field + ":", 0) == 0) return std::atol(line.c_str() + field.size() + 1);
  }
  return 0;
}

// Point i of a trunk-sized cylinder of 20 m at a UTM-like position, to the millimetre.
void point(std::uint64_t i, double p[3]) {
  const double t = static_cast<double>(i) * 0.618033988749895;
  const double a = (t - std::floor(t)) * 6.283185307179586;
  const double h = 20.0 * static_cast<double>(i % 1000003) / 1000003.0;
  p[0] = 500000.0 + std::round(1000.0 * (0.3 + 2.0 * std::cos(a) * (1.0 - h / 25.0))) / 1000.0;
  p[1] = 5200000.0 + std::round(1000.0 * (0.7 + 2.0 * std::sin(a) * (1.0 - h / 25.0))) / 1000.0;
  p[2] = 250.0 + std::round(1000.0 * h) / 1000.0;
}

void put(std::string& out, const void* value, std::size_t n) {
  out.append(static_cast<const char*>(value), n);
}

// Point i as a LAS record's x y z integers (millimetres from 500000 5200000 0), appended.
void put_integers(std::uint64_t i, std::string& out) {
  double p[3];
  point(i, p);
  const std::int32_t x[3] = {static_cast<std::int32_t>(std::lround((p[0] - 500000) * 1000)),
                             static_cast<std::int32_t>(std::lround((p[1] - 5200000) * 1000)),
                             static_cast<std::int32_t>(std::lround(p[2] * 1000))};
  put(out, x, sizeof x);
}

// Writes the file in pieces of a few megabytes, `row(i, out)` appending point i.
template <typename Row>
void write(const std::string& path, const std::string& header, std::uint64_t n, Row row) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) throw std::runtime_error("cannot write " + path);
  std::string buffer = header;
  for (std::uint64_t i = 0; i < n; ++i) {
    row(i, buffer);
    if (buffer.size() > (std::size_t{4} << 20) || i + 1 == n) {
      std::fwrite(buffer.data(), 1, buffer.size(), f);
      buffer.clear();
    }
  }
  std::fclose(f);
}

// A LAS header: 1.2 of point format 0, or (`layered`) 1.4 of format 6 compressed, with the
// LASzip record of `vlr` bytes after it.
std::string las_header(std::uint64_t n, bool layered = false, std::size_t vlr = 0) {
  const std::uint16_t size = layered ? 375 : 227;
  std::string h(size, '\0');
  h.replace(0, 4, "LASF");
  h[24] = 1;
  h[25] = layered ? 4 : 2;
  auto set = [&](std::size_t at, const auto& v) {
    h.replace(at, sizeof v, reinterpret_cast<const char*>(&v), sizeof v);
  };
  set(94, size);
  set(96, static_cast<std::uint32_t>(size + vlr));
  set(100, std::uint32_t{layered ? 1u : 0u});
  set(104, static_cast<std::uint8_t>(layered ? 6 | 0x80 : 0));
  set(105, static_cast<std::uint16_t>(layered ? 30 : 20));
  set(107, static_cast<std::uint32_t>(layered ? 0 : n));
  if (layered) set(247, n);
  const double scale[3] = {0.001, 0.001, 0.001}, offset[3] = {500000, 5200000, 0};
  for (int i = 0; i < 3; ++i) {
    set(131 + 8 * i, scale[i]);
    set(155 + 8 * i, offset[i]);
  }
  return h;
}

void measure(const std::string& name, const std::string& path, std::uint64_t n) {
  {
    std::ofstream("/proc/self/clear_refs") << "5";  // restart the peak (VmHWM) from now
  }
  const long before = status_kb("VmRSS");
  const auto start = std::chrono::steady_clock::now();
  const lsys::core::PointCloud c = lsys::core::read_cloud(path);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const double growth = 1024.0 * static_cast<double>(status_kb("VmHWM") - before);
  const double packed = 12.0 * static_cast<double>(n);
  if (c.points.size() != n) throw std::runtime_error(name + " read the wrong number of points");
  fmt::print(
      "{:<6} {:>6.0f} MB  {:6.3f} s  {:6.2f} M points/s  peak RSS +{:.0f} MB = {:.2f} x 12 "
      "B/point\n",
      name, static_cast<double>(std::filesystem::file_size(path)) / 1e6, seconds,
      static_cast<double>(n) / seconds / 1e6, growth / 1e6, growth / packed);
  std::filesystem::remove(path);
}

}  // namespace

int main(int argc, char** argv) {
  const auto n = static_cast<std::uint64_t>((argc > 1 ? std::atof(argv[1]) : 10.0) * 1e6);
  const std::string dir = std::filesystem::temp_directory_path().string() + "/lsys-read-bench-";
  fmt::print("{} points\n", n);

  write(dir + "cloud.xyz", "x y z\n", n, [](std::uint64_t i, std::string& out) {
    double p[3];
    point(i, p);
    fmt::format_to(std::back_inserter(out), "{:.3f} {:.3f} {:.3f}\n", p[0], p[1], p[2]);
  });
  measure("xyz", dir + "cloud.xyz", n);

  const std::string ply = fmt::format(
      "ply\nformat binary_little_endian 1.0\nelement vertex {}\nproperty double x\n"
      "property double y\nproperty double z\nproperty uchar intensity\nend_header\n",
      n);
  write(dir + "cloud.ply", ply, n, [](std::uint64_t i, std::string& out) {
    double p[3];
    point(i, p);
    put(out, p, sizeof p);
    out.push_back(static_cast<char>(i & 0xff));
  });
  measure("ply", dir + "cloud.ply", n);

  write(dir + "cloud.las", las_header(n), n, [](std::uint64_t i, std::string& out) {
    put_integers(i, out);
    out.append(8, '\0');  // intensity, return bits, class, angle, user data, source id
  });
  // The same points as LAZ, written by lsys's own LASzip coder.
  lsys::core::write_cloud(lsys::core::read_cloud(dir + "cloud.las"), dir + "cloud.laz");
  measure("las", dir + "cloud.las", n);
  measure("laz", dir + "cloud.laz", n);

  // The same points as LAS 1.4 point format 6 (returns, a class, GPS times) in LASzip's layers.
  {
    std::string records;
    records.reserve(n * 30);
    for (std::uint64_t i = 0; i < n; ++i) {
      put_integers(i, records);
      const std::uint16_t intensity = static_cast<std::uint16_t>(i % 4096);
      put(records, &intensity, 2);
      records += static_cast<char>(1 | (1 + i % 3) << 4);  // return 1 of 1 to 3
      records += '\0';
      records += static_cast<char>(i % 7 == 0 ? 2 : 5);  // ground or vegetation
      records.append(5, '\0');                           // user data, angle, source
      const double gps = 1e-5 * static_cast<double>(i);
      put(records, &gps, 8);
    }
    lsys::core::io::LazItems items;
    items.point14 = true;
    const std::string vlr = lsys::core::io::laszip_record(items);
    std::string file = las_header(n, true, vlr.size()) + vlr;
    file += lsys::core::io::laz_points(records, items, file.size());
    std::ofstream(dir + "cloud14.laz", std::ios::binary) << file;
  }
  measure("laz14", dir + "cloud14.laz", n);

  // The same points as E57 (the tests' writer): millimetre scaled integers about the scan's
  // pose, in packets of 8 kB a field, with the row index field beside them.
  {
    lsys::test::E57Scan scan;
    scan.translation = {500000, 5200000, 250};
    scan.minimum = -(1 << 20), scan.maximum = 1 << 20;
    scan.stream_bytes = 8000;
    scan.points.resize(n);
    for (std::uint64_t i = 0; i < n; ++i) {
      double p[3];
      point(i, p);
      scan.points[i] = {p[0] - 500000, p[1] - 5200000, p[2] - 250};
    }
    std::ofstream(dir + "cloud.e57", std::ios::binary) << lsys::test::e57_file({scan});
  }
  measure("e57", dir + "cloud.e57", n);
}
