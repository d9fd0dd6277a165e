// The topology extraction of the paper's Steps 1-6 and beyond: a cloud → the fine skeleton
// of Tree (cross-sections fitted per layer, linked across layers, forks, pruned and
// smoothed). Tree::nodes and segments are then filled by build_topology.
#pragma once

#include <functional>
#include <string>

#include "lsys/core/point_cloud.hpp"
#include "lsys/extractor/tree.hpp"

namespace lsys::extract {

enum class Slicing { Geodesic, Height };

// Wood/leaf separation: Auto removes the leaves where they are detected (at least 5% of the
// points), Keep measures every point as wood, Remove always removes what it finds.
enum class Leaves { Auto, Keep, Remove };

struct Options {
  Slicing slicing = Slicing::Geodesic;
  Leaves leaves = Leaves::Auto;
  double interval = 0;   // layer interval; 0 picks one from the cloud
  double thickness = 0;  // height slicing: layer thickness; 0 means the interval
  double voxel = 0;      // downsampling voxel; 0 picks one from the interval
  unsigned threads = 0;  // 0: all cores
  // Called now and then with a stage name and the fraction of the work done.
  std::function<void(const std::string& stage, double fraction)> progress;
};

// The tree's allometry r = a · L^b, L the length of skeleton a node carries (taper.cpp).
struct Taper {
  bool fitted = false;           // false: no section measured well enough to fit a; radii as fitted
  double a = 0, exponent = 0.5;  // r = a L^exponent
  double resolved = 0;           // radii under it are bounded by the model
  std::size_t fitted_nodes = 0;  // nodes whose sections fitted a
  std::size_t bounded = 0;       // nodes whose radius the model or the parent lowered
};

// What the extraction measured on the way, for the report.
struct Stats {
  double spacing = 0;  // median distance between neighbouring points
  double interval = 0, voxel = 0;
  std::size_t points = 0, kept = 0;  // points after downsampling and noise removal
  std::size_t noise = 0;             // points removed as noise
  std::size_t ground = 0;            // points removed as the ground around the tree's foot
  std::size_t leaves = 0;            // points classified as leaves
  double leaf_fraction = 0;          // of the points reached from the root
  bool leaves_removed = false;       // whether they were left out of the wood
  std::size_t layers = 0;            // slices
  std::size_t sections = 0;          // cross-sections fitted
  std::size_t closed = 0;            // of which closed contours (the rest circle fits)
  std::size_t pruned = 0;            // spurious twigs removed
  double scatter = 0;                // the points' scatter about the thick branches' surface
  Taper taper;
};

// Throws core::CloudError when there is no tree to extract (too few points, no stem).
Tree skeletonize(const core::PointCloud& cloud, const Options& options, Stats* stats = nullptr);

}  // namespace lsys::extract
