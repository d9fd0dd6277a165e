// What the extractor measures in a cloud: the fine skeleton (one node per cross-section),
// and the topology the paper tabulates (Tables 1-3): topological nodes N_ij (the root,
// forks and tips; i is the layer, i.e. the topological depth from 1 at the root, j the
// serial number within the layer) and branch segments L_ij between them, each with its
// parameters F_ij(d, l, r, a). Positions are in the working frame of the cloud (Z up,
// relative to core::PointCloud::origin), in the cloud's units.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lsys/core/skeleton.hpp"

namespace lsys::extract {

// A node of Table 1: the root, a fork (2 or more children), a tip or a joint.
struct TopoNode {
  std::size_t skeleton = 0;           // index in Tree::skeleton
  std::ptrdiff_t parent = -1;         // index in Tree::nodes; -1 for the root
  std::vector<std::size_t> children;  // indices in Tree::nodes
  int layer = 1;                      // i of N_ij: 1 for the root
  int serial = 1;                     // j of N_ij: 1, 2, ... within the layer, in node order
};

// A branch segment of Tables 2 and 3: the skeleton path from a node to one of its children.
struct Segment {
  std::size_t start = 0, end = 0;     // indices in Tree::nodes
  std::ptrdiff_t parent = -1;         // index in Tree::segments; -1 for the first
  std::vector<std::size_t> children;  // indices in Tree::segments
  std::vector<std::size_t> path;      // skeleton nodes from start to end, both included
  int layer = 1, serial = 1;          // i, j of L_ij (layer of the start node)
  // F_ij(d, l, r, a): d is the frame (columns H, L, U) with H along start → end and L
  // horizontal where H is not vertical; l the length along the path; r the radius at the
  // start; a = r / r(parent segment), 1 for the first segment.
  Eigen::Matrix3d frame = Eigen::Matrix3d::Identity();
  double length = 0;
  double radius = 0;
  double attenuation = 1;
};

struct Tree {
  // The fine skeleton: one node per cross-section, its id its index and its parent its
  // parent's index; node 0 is the root.
  std::vector<core::SkeletonNode> skeleton;
  // Skeleton nodes that are topological nodes even with one child (e.g. where a twig was
  // lost), in increasing order.
  std::vector<std::size_t> joints;
  std::vector<TopoNode> nodes;
  std::vector<Segment> segments;
  // The cloud's points the skeleton was measured from (indices in core::PointCloud::points):
  // neither noise nor ground nor leaves.
  std::vector<std::uint32_t> points;
  // The cloud's points removed as leaves (empty when the leaves were kept as wood).
  std::vector<std::uint32_t> leaves;
};

// The name of node or segment (i, j): "N" or "L", then i and j joined by '.', e.g. "N2.1".
std::string node_name(const TopoNode& n);
std::string segment_name(const Segment& s);

// The fork class of a node with `children` children: "tip" (0), "I" (1, a joint or the
// root), "Y" (2), "K" (3), "N4", "N5", ... (4 or more).
std::string fork_class(std::size_t children);

// Fills nodes and segments (with their layers, serials and parameters) from the skeleton.
// The root is the skeleton's node 0.
void build_topology(Tree& tree);

}  // namespace lsys::extract
