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

// What run_scan does after compiling, for the demo too: the tree grown, meshed and scanned
// (the cloud and its true skeleton), and those written with the one-line summary.
struct Scanned {
  scan::Cloud cloud;
  core::Skeleton truth;
};
Scanned scan_tree(const ir::Program& p, const ScanCommand& c);
void write_scan(const Scanned& s, const ScanCommand& c);

}  // namespace lsys::cli
