// build_topology(): the paper's topological nodes N_ij and branch segments L_ij (Tables 1-3)
// with their parameters F_ij(d, l, r, a), from the fine skeleton.
//
// The topological nodes are the root, the forks (2 or more children), the tips and the
// joints (Tree::joints); a skeleton node with one child is otherwise a point of a
// segment's path. Nodes are numbered breadth first: layer by layer and, within a layer, by
// their parent's serial, then by the skeleton index of the first node of their path. That is
// the order of the paper's Tables 1-3: N3.1, N3.2 and N3.3 are the children of N2.1 in turn.
// Every node but the root ends exactly one segment, so segment k ends at node k + 1 and the
// segments come in the same order; a segment's layer is its start node's, and its serial
// counts the segments that start in that layer.
#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "lsys/core/error.hpp"
#include "lsys/extractor/tree.hpp"

namespace lsys::extract {
namespace {

using Children = std::vector<std::vector<std::size_t>>;

// The children of every skeleton node, in index order. Throws core::InternalError when
// node 0 is not the root or a parent index is out of range.
Children skeleton_children(const std::vector<core::SkeletonNode>& skeleton) {
  Children children(skeleton.size());
  for (std::size_t k = 0; k < skeleton.size(); ++k) {
    const std::ptrdiff_t p = skeleton[k].parent;
    if (k == 0 && p != -1) throw core::InternalError("skeleton node 0 is not the root");
    if (k == 0) continue;
    if (p < 0 || static_cast<std::size_t>(p) >= skeleton.size())
      throw core::InternalError(fmt::format("skeleton node {} has no valid parent ({})", k, p));
    children[static_cast<std::size_t>(p)].push_back(k);
  }
  return children;
}

bool topological(const Tree& tree, const Children& children, std::size_t k) {
  return k == 0 || children[k].size() != 1 ||
         std::binary_search(tree.joints.begin(), tree.joints.end(), k);
}

// The skeleton path from `from` through its child `first` to the next topological node.
std::vector<std::size_t> walk(const Tree& tree, const Children& children, std::size_t from,
                              std::size_t first) {
  std::vector<std::size_t> path{from, first};
  while (!topological(tree, children, path.back())) path.push_back(children[path.back()][0]);
  return path;
}

// Columns H, L, U: H along from → to (+Z when they coincide), L = Z × H normalised, or −X
// made perpendicular to H when H is vertical (the turtle's initial L), U = H × L.
Eigen::Matrix3d chord_frame(const Eigen::Vector3d& from, const Eigen::Vector3d& to) {
  Eigen::Vector3d h = to - from;
  h = h.norm() > 1e-12 ? Eigen::Vector3d(h.normalized()) : Eigen::Vector3d::UnitZ();
  Eigen::Vector3d l = Eigen::Vector3d::UnitZ().cross(h);
  if (l.norm() < 1e-9) l = -Eigen::Vector3d::UnitX() + h.x() * h;
  l.normalize();
  Eigen::Matrix3d frame;
  frame.col(0) = h;
  frame.col(1) = l;
  frame.col(2) = h.cross(l);
  return frame;
}

double path_length(const Tree& tree, const std::vector<std::size_t>& path) {
  double length = 0;
  for (std::size_t k = 1; k < path.size(); ++k)
    length += (tree.skeleton[path[k]].position - tree.skeleton[path[k - 1]].position).norm();
  return length;
}

// The radius at the segment's start: its start node's, unless that node is a fork, whose
// cross-section belongs to the parent segment; then the radius of the first node after it.
double start_radius(const Tree& tree, const Children& children,
                    const std::vector<std::size_t>& path) {
  return tree.skeleton[path[children[path[0]].size() >= 2 ? 1 : 0]].radius;
}

Segment make_segment(const Tree& tree, const Children& children, std::size_t start,
                     std::size_t first) {
  Segment s;
  s.start = start;
  s.end = tree.nodes.size();
  s.parent = static_cast<std::ptrdiff_t>(start) - 1;
  s.path = walk(tree, children, tree.nodes[start].skeleton, first);
  s.layer = tree.nodes[start].layer;
  s.frame =
      chord_frame(tree.skeleton[s.path.front()].position, tree.skeleton[s.path.back()].position);
  s.length = path_length(tree, s.path);
  s.radius = start_radius(tree, children, s.path);
  if (s.parent >= 0) {
    const double r = tree.segments[static_cast<std::size_t>(s.parent)].radius;
    s.attenuation = r > 0 ? s.radius / r : 1;
  }
  return s;
}

// The next serial in `layer` (1, 2, ...), counting in `counts`.
int next_serial(std::vector<int>& counts, int layer) {
  const auto i = static_cast<std::size_t>(layer);
  if (counts.size() <= i) counts.resize(i + 1, 0);
  return ++counts[i];
}

}  // namespace

std::string node_name(const TopoNode& n) {
  return fmt::format("N{}.{}", n.layer, n.serial);
}

std::string segment_name(const Segment& s) {
  return fmt::format("L{}.{}", s.layer, s.serial);
}

std::string fork_class(std::size_t children) {
  switch (children) {
    case 0: return "tip";
    case 1: return "I";
    case 2: return "Y";
    case 3: return "K";
    default: return fmt::format("N{}", children);
  }
}

void build_topology(Tree& tree) {
  tree.nodes.clear();
  tree.segments.clear();
  if (tree.skeleton.empty()) return;
  const Children children = skeleton_children(tree.skeleton);
  std::vector<int> node_serials, segment_serials;
  std::size_t reached = 1;
  tree.nodes.push_back(TopoNode{0, -1, {}, 1, next_serial(node_serials, 1)});
  for (std::size_t k = 0; k < tree.nodes.size(); ++k) {  // the vector is the queue
    for (std::size_t first : children[tree.nodes[k].skeleton]) {
      Segment s = make_segment(tree, children, k, first);
      s.serial = next_serial(segment_serials, s.layer);
      reached += s.path.size() - 1;
      const int layer = tree.nodes[k].layer + 1;
      tree.nodes[k].children.push_back(s.end);
      if (s.parent >= 0)
        tree.segments[static_cast<std::size_t>(s.parent)].children.push_back(tree.segments.size());
      tree.nodes.push_back(TopoNode{s.path.back(),
                                    static_cast<std::ptrdiff_t>(k),
                                    {},
                                    layer,
                                    next_serial(node_serials, layer)});
      tree.segments.push_back(std::move(s));
    }
  }
  if (reached != tree.skeleton.size())
    throw core::InternalError(
        fmt::format("{} of the {} skeleton nodes are not connected to the root",
                    tree.skeleton.size() - reached, tree.skeleton.size()));
}

}  // namespace lsys::extract
