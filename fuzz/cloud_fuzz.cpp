// Fuzz target: the point-cloud reader every command reads clouds with. The first byte picks
// the format (and the up axis and --skip-invalid); the rest is written to a file of that
// extension and read back. A CloudError is a correct outcome; a point that is not finite, a
// colour outside 0..1 or colours that do not match the points, or anything else escaping, is
// a finding.
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <string>

#include "lsys/core/point_cloud.hpp"

namespace {

[[noreturn]] void finding(const char* what) {
  std::fprintf(stderr, "cloud_fuzz: %s\n", what);
  std::abort();
}

void check(const lsys::core::PointCloud& cloud) {
  for (const Eigen::Vector3f& p : cloud.points)
    if (!p.allFinite()) finding("a point that is not finite was read");
  if (!cloud.rgb.empty() && cloud.rgb.size() != cloud.points.size())
    finding("the colours do not match the points");
  for (const std::array<float, 3>& c : cloud.rgb)
    for (float v : c)
      if (!(v >= 0 && v <= 1)) finding("a colour outside 0..1 was read");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kExtensions[] = {".xyz", ".pts", ".ptx", ".ply", ".las", ".csv", ".laz",
                                            ".e57"};
  constexpr unsigned kFormats = std::size(kExtensions);
  const unsigned selector = data[0];
  const std::string path =
      "/tmp/lsys_cloud_fuzz_" + std::to_string(::getpid()) + kExtensions[selector % kFormats];
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  lsys::core::ReadOptions options;
  options.up = static_cast<lsys::core::Up>((selector / kFormats) % 3);
  options.skip_invalid = (selector / (3 * kFormats)) % 2 != 0;
  options.colours = true;
  try {
    check(lsys::core::read_cloud(path, options));
  } catch (const lsys::core::CloudError&) {
  }
  std::remove(path.c_str());
  return 0;
}
