// lsys extract: its options, declared here because the demo extracts too.
#pragma once

#include <string>

#include "common.hpp"
#include "lsys/core/point_cloud.hpp"
#include "lsys/extractor/emit.hpp"
#include "lsys/extractor/skeletonize.hpp"

namespace lsys::cli {

struct ExtractCommand {
  std::string cloud, output, tables, skeleton, report;
  extract::Mode mode = extract::Mode::Compact;
  core::ReadOptions read;
  extract::Options options;
};
int run_extract(const ExtractCommand& c);

}  // namespace lsys::cli
