// lsys scan: its options, declared here because the demo scans too.
#pragma once

#include <string>

#include "common.hpp"
#include "lsys/scan/scan.hpp"

namespace lsys::cli {

struct ScanCommand {
  std::string file, output, truth;
  GeometryArgs geometry;
  scan::ScanOptions options;
  scan::FoliageOptions foliage;
};
int run_scan(const ScanCommand& c);

}  // namespace lsys::cli
