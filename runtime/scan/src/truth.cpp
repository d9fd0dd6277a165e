// write_truth_csv(): the skeleton the turtle drew, as `scan --truth` writes it.
#include <cstdio>

#include <fmt/format.h>

#include "lsys/core/files.hpp"
#include "lsys/scan/scan.hpp"

namespace lsys::scan {

void write_truth_csv(const core::Skeleton& truth, const std::string& path) {
  core::write_atomically(path, [&](std::FILE* f) {
    fmt::print(f, "node_id,parent_id,x,y,z,radius\n");
    for (const core::SkeletonNode& t : truth.nodes) {
      const std::string parent = t.parent < 0 ? std::string() : fmt::format("{}", t.parent);
      fmt::print(f, "{},{},{:.9g},{:.9g},{:.9g},{:.9g}\n", t.id, parent, t.position.x(),
                 t.position.y(), t.position.z(), t.radius);
    }
  });
}

}  // namespace lsys::scan
