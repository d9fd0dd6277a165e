// Tree skeletons, the value every pipeline exchanges: nodes with a parent, a position and a
// radius (the true skeleton the turtle drew, a skeleton read from a CSV file, the measured
// one in a cloud's frame). A skeleton may have several roots.
#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace lsys::core {

struct SkeletonNode {
  std::int64_t id = 0;
  std::int64_t parent = -1;  // -1 for a root
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  double radius = 0;  // see Radii
};

// What a node's radius stands for. Segment: the edge from its parent to it, as the turtle
// draws a segment (a branch's radius steps at a fork, where one node cannot stand for both
// sides). Taper: the branch at the node, varying linearly along each edge (PypeTree's models).
enum class Radii { Segment, Taper };

// The radius at t (0 to 1) along the edge from node a to its child b.
inline double edge_radius(const SkeletonNode& a, const SkeletonNode& b, double t, Radii radii) {
  return radii == Radii::Taper ? a.radius + t * (b.radius - a.radius) : b.radius;
}

struct Skeleton {
  std::vector<SkeletonNode> nodes;
};

}  // namespace lsys::core
