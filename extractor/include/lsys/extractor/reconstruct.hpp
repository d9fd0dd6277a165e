// The one call of the extracting pipeline: a point cloud → its skeleton, the topology tables
// of the paper, a grammar (exact or compact) and the report of what was measured and written;
// in exact mode the grammar is grown again and its skeleton compared with the measured one
// (the regrowth check). The command line, the demo, the fuzz targets and the tests call it
// rather than chaining skeletonize, build_topology and the emitters.
#pragma once

#include <cstddef>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "lsys/core/point_cloud.hpp"
#include "lsys/core/skeleton.hpp"
#include "lsys/extractor/emit.hpp"
#include "lsys/extractor/measure.hpp"
#include "lsys/extractor/skeletonize.hpp"
#include "lsys/extractor/tree.hpp"

namespace lsys::extract {

struct ReconstructOptions {
  Mode mode = Mode::Compact;
  Options skeleton;    // slicing, scales and threads; its progress is not used
  std::string source;  // the cloud's path: the report's "source", the grammar header's file name
  // Called now and then with a stage name and the fraction of the whole extraction done, of
  // which reading the cloud (before this call) is the first 5%.
  std::function<void(const std::string& stage, double fraction)> progress;
};

struct Reconstruction {
  Tree tree;  // the fine skeleton and its topology, in the cloud's working frame
  Stats stats;
  Grammar grammar;
  std::string text;           // the grammar as the canonical printer writes it
  Measurements measurements;  // the report's "tree"
  std::size_t forks = 0;      // topological nodes with two or more children
  int layers = 0;             // topological layers
  // What was read, measured and written, in the order `extract --report` writes it; the
  // caller adds "seconds".
  nlohmann::ordered_json report;
};

// Throws core::InputError (its message starting with options.source) when the cloud holds no
// tree to extract.
Reconstruction reconstruct(const core::PointCloud& cloud, const ReconstructOptions& options);

// The measured skeleton in the cloud's file frame (ids are the nodes' indices).
core::Skeleton file_skeleton(const Tree& tree, const core::PointCloud& cloud);

}  // namespace lsys::extract
