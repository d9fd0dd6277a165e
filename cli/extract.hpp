// lsys extract: its options, declared here because the demo extracts too.
#pragma once

#include <string>

#include "common.hpp"
#include "lsys/core/point_cloud.hpp"
#include "lsys/extractor/emit.hpp"
#include "lsys/extractor/reconstruct.hpp"
#include "lsys/extractor/skeletonize.hpp"

namespace lsys::cli {

struct ExtractCommand {
  std::string cloud, output, tables, skeleton, report;
  extract::Mode mode = extract::Mode::Compact;
  core::ReadOptions read;
  extract::Options options;
};
int run_extract(const ExtractCommand& c);

// What run_extract does around reconstruct(), for the demo too: reads the cloud (an unreadable
// file an IoError, skipped points told on stderr), writes the grammar, skeleton, tables and
// report that `c` names (all or none), and the one-line summary.
core::PointCloud read_input_cloud(const std::string& path, const core::ReadOptions& read);
void write_reconstruction(const extract::Reconstruction& r, const core::PointCloud& cloud,
                          const ExtractCommand& c);
std::string summary(const std::string& output, const core::PointCloud& cloud,
                    const extract::Reconstruction& r, double seconds);

}  // namespace lsys::cli
