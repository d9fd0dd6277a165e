// truth_skeleton() and write_truth_csv(): the turtle's segments as a tree of nodes.
#include <cstdio>

#include <fmt/format.h>

#include "lsys/core/files.hpp"
#include "lsys/scan/scan.hpp"

namespace lsys::scan {

std::vector<TruthNode> truth_skeleton(const geom::Geometry& g) {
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
  std::vector<TruthNode> nodes(static_cast<std::size_t>(next));
  for (std::size_t i = 0; i < n; ++i) {
    const geom::Segment& s = g.segments[i];
    std::int64_t start;
    if (root[i] >= 0) {
      TruthNode& r = nodes[static_cast<std::size_t>(root[i])];
      r = {root[i], -1, s.start, s.radius};
      start = root[i];
    } else {
      start = end[static_cast<std::size_t>(s.parent)];
    }
    nodes[static_cast<std::size_t>(end[i])] = {end[i], start, s.end, s.radius};
  }
  return nodes;
}

void write_truth_csv(const std::vector<TruthNode>& nodes, const std::string& path) {
  core::write_atomically(path, [&](std::FILE* f) {
    fmt::print(f, "node_id,parent_id,x,y,z,radius\n");
    for (const TruthNode& t : nodes) {
      const std::string parent = t.parent < 0 ? std::string() : fmt::format("{}", t.parent);
      fmt::print(f, "{},{},{:.9g},{:.9g},{:.9g},{:.9g}\n", t.id, parent, t.position.x(),
                 t.position.y(), t.position.z(), t.radius);
    }
  });
}

}  // namespace lsys::scan
