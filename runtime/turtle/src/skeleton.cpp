// skeleton_of(): the turtle's segments as a tree of nodes.
#include "lsys/turtle/skeleton.hpp"

namespace lsys::turtle {

core::Skeleton skeleton_of(const geom::Geometry& g) {
  const std::size_t n = g.segments.size();
  // Ids in segment order: a root node (for a segment without a parent) before the end node.
  std::vector<std::int64_t> root(n, -1), end(n, -1);
  std::int64_t next = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t p = g.segments[i].parent;
    if (p == geom::kNone || p < 0 || static_cast<std::size_t>(p) >= n ||
        static_cast<std::size_t>(p) == i)
      root[i] = next++;
    end[i] = next++;
  }
  core::Skeleton skeleton;
  std::vector<core::SkeletonNode>& nodes = skeleton.nodes;
  nodes.resize(static_cast<std::size_t>(next));
  for (std::size_t i = 0; i < n; ++i) {
    const geom::Segment& s = g.segments[i];
    std::int64_t start;
    if (root[i] >= 0) {
      core::SkeletonNode& r = nodes[static_cast<std::size_t>(root[i])];
      r = {root[i], -1, s.start, s.radius};
      start = root[i];
    } else {
      start = end[static_cast<std::size_t>(s.parent)];
    }
    nodes[static_cast<std::size_t>(end[i])] = {end[i], start, s.end, s.radius};
  }
  return skeleton;
}

}  // namespace lsys::turtle
