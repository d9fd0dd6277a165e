// lsys extract: its options, declared here because the demo extracts too.
#pragma once

#include <chrono>
#include <functional>
#include <string>

#include "common.hpp"
#include "lsys/core/point_cloud.hpp"
#include "lsys/extractor/emit.hpp"
#include "lsys/extractor/reconstruct.hpp"
#include "lsys/extractor/skeletonize.hpp"

namespace lsys::cli {

struct ExtractCommand {
  std::string cloud, output, tables, skeleton, report, measurements, qsm;
  extract::Mode mode = extract::Mode::Compact;
  core::ReadOptions read;
  extract::Options options;
};
int run_extract(const ExtractCommand& c);

// What run_extract does, for the demo too: reads the cloud (an unreadable file an IoError,
// skipped points told on stderr); calls reconstruct() as `c` asks, the report's "seconds"
// counted from `start`, and writes the grammar, skeleton, tables and report that `c` names
// (all or none); and the one-line summary.
core::PointCloud read_input_cloud(const std::string& path, const core::ReadOptions& read);
extract::Reconstruction reconstruct_and_write(
    const core::PointCloud& cloud, const ExtractCommand& c,
    std::chrono::steady_clock::time_point start,
    const std::function<void(const std::string&, double)>& progress = {});
std::string summary(const std::string& output, const core::PointCloud& cloud,
                    const extract::Reconstruction& r);

}  // namespace lsys::cli
