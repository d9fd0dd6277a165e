// Fuzz target: every point-cloud reader, the extractor's and the one `lsys render` draws clouds
// (with their colours) from. The first byte picks the format (and the up axis and
// --skip-invalid); the rest is written to a file of that extension and read back by both. A
// CloudError or RenderError is a correct outcome; a point that is not finite, or anything else
// escaping, is a finding.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "lsys/core/point_cloud.hpp"
#include "lsys/render/render.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const char* const kExtensions[] = {".xyz", ".pts", ".ptx", ".ply", ".las", ".csv"};
  const unsigned selector = data[0];
  const std::string path = "/tmp/lsys_cloud_fuzz_" + std::to_string(::getpid()) +
                           kExtensions[selector % 6];
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  lsys::core::ReadOptions options;
  options.up = static_cast<lsys::core::Up>((selector / 6) % 3);
  options.skip_invalid = (selector / 18) % 2 != 0;
  try {
    lsys::core::PointCloud cloud = lsys::core::read_cloud(path, options);
    for (const Eigen::Vector3f& p : cloud.points)
      if (!p.allFinite()) {
        std::fprintf(stderr, "cloud_fuzz: a point that is not finite was read\n");
        std::abort();
      }
  } catch (const lsys::core::CloudError&) {
  }
  try {
    std::vector<float> xyz, rgb;
    lsys::render::read_points(path, xyz, rgb);
  } catch (const lsys::render::RenderError&) {
  }
  std::remove(path.c_str());
  return 0;
}
