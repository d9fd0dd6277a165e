// What refine.cpp and stretches.cpp share about a fine skeleton's chains (root at 0, every
// parent before its children).
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "lsys/extractor/tree.hpp"

namespace lsys::extract {

// Node i's parent (i must not be the root).
std::size_t parent_of(const std::vector<core::SkeletonNode>& s, std::size_t i);

// The unit direction of a line fitted (principal axis) through the points, oriented from
// the first to the last; their mean into `mean`.
Eigen::Vector3d line_direction(const std::vector<Eigen::Vector3d>& pts, Eigen::Vector3d& mean);

// The median of each node's radius and its neighbours' along its chain, 3 each way, leaving
// out radii of 0 (sections too small to measure: a single point); 0 when all are.
std::vector<double> chain_medians(const std::vector<core::SkeletonNode>& s,
                                  const std::vector<std::vector<std::size_t>>& children);

// The largest radius of node i's ten nearest ancestors (0 for the root).
double largest_ancestor(const std::vector<core::SkeletonNode>& s, std::size_t i);

}  // namespace lsys::extract
