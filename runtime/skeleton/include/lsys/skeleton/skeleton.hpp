// Tree skeletons: nodes with a parent, a position and a radius, read from and written to
// the `node_id,parent_id,x,y,z,radius` CSV that `lsys extract --skeleton` and `lsys scan
// --truth` exchange (see /work/shared/data/README.md). A skeleton may have several roots.
#pragma once

#include "lsys/core/error.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace lsys::skeleton {

struct Node {
  std::int64_t id = 0;
  std::int64_t parent = -1;  // -1 for a root
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double radius = 0;  // see Radii
};

// What a node's radius stands for. Segment: the edge from its parent to it, as `scan
// --truth` writes a turtle segment's (a branch's radius steps at a fork, where one node
// cannot stand for both sides). Taper: the branch at the node, varying linearly along each
// edge (PypeTree's models).
enum class Radii { Segment, Taper };

// The radius at t (0 to 1) along the edge from node a to its child b.
inline double edge_radius(const Node& a, const Node& b, double t, Radii radii) {
  return radii == Radii::Taper ? a.radius + t * (b.radius - a.radius) : b.radius;
}

struct Skeleton {
  std::vector<Node> nodes;
};

// A malformed file or skeleton. Messages read `path:line: what`.
struct SkeletonError : core::InputError {
  using core::InputError::InputError;
};

// Reads `node_id,parent_id,x,y,z,radius` (the header line is required; PypeTree's
// `parent_node_id` is accepted too). The parent field is empty for a root. Blank lines are
// skipped. Throws SkeletonError naming the file and line for a bad header, a wrong field
// count, a non-numeric, non-finite (or negative radius) value, a duplicate id, a parent that
// does not exist, or a cycle.
Skeleton read_csv(const std::string& path);

// Writes the CSV (shortest round-trip numbers) to a temporary file beside `path`, then
// renames it. Throws SkeletonError for a skeleton that could not be read back (see
// parent_indices), core::IoError when the file cannot be written.
void write_csv(const Skeleton& s, const std::string& path);

// The index in `s.nodes` of each node's parent (-1 for a root). Throws SkeletonError on a
// duplicate id, a missing parent or a cycle (for skeletons built in memory).
std::vector<std::ptrdiff_t> parent_indices(const Skeleton& s);

// The indices of each node's children, in node order.
std::vector<std::vector<std::size_t>> children(const Skeleton& s);

// The indices of the fork nodes (two or more children), in node order.
std::vector<std::size_t> forks(const Skeleton& s);

// The number of children of node `index`.
std::size_t fork_degree(const Skeleton& s, std::size_t index);

// Sum over non-root nodes of the distance to the parent.
double total_length(const Skeleton& s);

struct Sample {
  Eigen::Vector3d position;
  double radius;
  double length;     // skeleton length this sample stands for (0 for node samples)
  std::size_t edge;  // index of the edge's child node
};

// Every edge (node to parent) cut into ceil(length / step) equal pieces, one sample at the
// middle of each piece carrying its length and the radius there; then one zero-length
// sample at every node (so extremities are represented exactly). `step` must be > 0.
std::vector<Sample> resample(const Skeleton& s, double step, Radii radii = Radii::Segment);

}  // namespace lsys::skeleton
