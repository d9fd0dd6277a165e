// Skeleton files and structure: core::Skeleton read from and written to the
// `node_id,parent_id,x,y,z,radius` CSV that `lsys extract --skeleton` and `lsys scan --truth`
// exchange (PypeTree's model format, the parent empty for a root), and its forks and lengths.
#pragma once

#include "lsys/core/error.hpp"
#include "lsys/core/skeleton.hpp"

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace lsys::skeleton {

// A malformed file or skeleton. Messages read `path:line: what`.
struct SkeletonError : core::InputError {
  using core::InputError::InputError;
};

// Reads `node_id,parent_id,x,y,z,radius` (the header line is required; PypeTree's
// `parent_node_id` is accepted too). The parent field is empty for a root. Blank lines are
// skipped. Throws SkeletonError naming the file and line for a bad header, a wrong field
// count, a non-numeric, non-finite (or negative radius) value, a duplicate id, a parent that
// does not exist, or a cycle.
core::Skeleton read_csv(const std::string& path);

// Writes the CSV (shortest round-trip numbers) to a temporary file beside `path`, then
// renames it. Throws SkeletonError for a skeleton that could not be read back (see
// parent_indices), core::IoError when the file cannot be written.
void write_csv(const core::Skeleton& s, const std::string& path);

// The index in `s.nodes` of each node's parent (-1 for a root). Throws SkeletonError on a
// duplicate id, a missing parent or a cycle (for skeletons built in memory).
std::vector<std::ptrdiff_t> parent_indices(const core::Skeleton& s);

// The indices of each node's children, in node order.
std::vector<std::vector<std::size_t>> children(const core::Skeleton& s);

// The indices of the fork nodes (two or more children), in node order.
std::vector<std::size_t> forks(const core::Skeleton& s);

// The number of children of node `index`.
std::size_t fork_degree(const core::Skeleton& s, std::size_t index);

// Sum over non-root nodes of the distance to the parent.
double total_length(const core::Skeleton& s);

struct Sample {
  Eigen::Vector3d position;
  double radius;
  double length;     // skeleton length this sample stands for (0 for node samples)
  std::size_t edge;  // index of the edge's child node
};

// Every edge (node to parent) cut into ceil(length / step) equal pieces, one sample at the
// middle of each piece carrying its length and the radius there; then one zero-length
// sample at every node (so extremities are represented exactly). `step` must be > 0.
std::vector<Sample> resample(const core::Skeleton& s, double step,
                             core::Radii radii = core::Radii::Segment);

}  // namespace lsys::skeleton
