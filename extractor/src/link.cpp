// Linking the clusters into a tree, and bridging the gaps that cut a branch.
//
// A tree over the clusters: shortest paths between centroids from the root's cluster, the one
// that holds the lowest level.
//
// A scan's gap (occlusion) can cut a branch: its part beyond the gap is then reached through
// whatever touches it (a neighbour's twigs), backwards from its far end, and the near part
// ends in a tip as thick as the branch, which no branch does. Such a tip (its parent's or
// grandparent's section at least two spacings in radius: the tip's own is often a few
// points) whose axis points, across up to 4 layers and within 30 degrees, at a voxel reached
// by a route at least a layer longer than across the gap, and reached from ahead (its
// cluster's parent lies beyond it, within 45 degrees of the axis), gets a bridge to the
// nearest such voxel.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <queue>

#include "grid.hpp"
#include "stages.hpp"

namespace lsys::extract {
namespace {

using Vec = Eigen::Vector3d;

// A tip as thick as a branch: its parent's or grandparent's section this many spacings in
// radius, where a twig's end holds a point or two across.
constexpr double kThickTipSpacings = 2;
// The far part lies ahead of the tip: within 30 degrees of its axis.
constexpr double kAimCone = std::numbers::pi / 6;
// The far part is reached from ahead: its cluster's parent lies beyond it, within 45 degrees
// of the tip's axis.
constexpr double kAheadCone = std::numbers::pi / 4;

// The voxel of cluster c farthest from the root.
std::uint32_t farthest(const Cluster& c, const std::vector<double>& dist) {
  std::uint32_t u = c.voxels.front();
  for (std::uint32_t v : c.voxels)
    if (dist[v] > dist[u]) u = v;
  return u;
}

}  // namespace

void link_clusters(Slices& s) {
  s.root = kNone;
  double best = kInf;
  for (std::uint32_t c = 0; c < s.clusters.size(); ++c)
    for (std::uint32_t v : s.clusters[c].voxels)
      if (s.level[v] < best) best = s.level[v], s.root = c;
  std::vector<double> d(s.clusters.size(), kInf);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  d[s.root] = 0;
  queue.emplace(0, s.root);
  while (!queue.empty()) {
    const auto [dc, c] = queue.top();
    queue.pop();
    if (dc > d[c]) continue;
    for (std::uint32_t a : s.adjacent[c]) {
      const double nd = dc + (s.clusters[a].centroid - s.clusters[c].centroid).norm();
      if (nd < d[a]) d[a] = nd, s.clusters[a].parent = c, queue.emplace(nd, a);
    }
  }
  for (std::uint32_t c = 0; c < s.clusters.size(); ++c)
    if (s.clusters[c].parent != kNone) s.clusters[s.clusters[c].parent].children.push_back(c);
}

bool bridge_gaps(const Slices& s, const PointSource& from, const Scales& scales, Reach& r) {
  const double gap = kMaxGapLayers * scales.interval;
  const Reached reached = reached_voxels(from.vox, r.dist);
  const Grid grid(reached.centers, gap);
  const std::vector<Vec>& centers = from.vox.centers;
  bool joined = false;
  for (const Cluster& c : s.clusters) {
    if (!c.children.empty() || c.parent == kNone) continue;
    const std::uint32_t grand = s.clusters[c.parent].parent;
    if (grand == kNone) continue;
    const Vec to_tip = c.centroid - s.clusters[grand].centroid;
    if (!(to_tip.norm() > 0)) continue;
    const Vec a = to_tip.normalized();
    if (std::max(fit_alone(from, s.clusters[c.parent].voxels, a).radius,
                 fit_alone(from, s.clusters[grand].voxels, a).radius) <
        kThickTipSpacings * scales.spacing)
      continue;
    const std::uint32_t u = farthest(c, r.dist);
    double best = kInf;
    std::uint32_t to = kNone;
    grid.within(centers[u], gap, [&](std::uint32_t j, double d2) {
      const std::uint32_t v = reached.ids[j];
      const Vec d = centers[v] - centers[u];
      const double l = std::sqrt(d2);
      // A route at least a layer longer than across the gap: the far part, not the tip's.
      if (!(l < best) || d.dot(a) < std::cos(kAimCone) * l ||
          !(r.dist[v] > r.dist[u] + l + scales.interval))
        return;
      const Cluster& t = s.clusters[s.cluster_of[v]];
      if (t.parent == kNone) return;
      const Vec front = t.centroid - s.clusters[t.parent].centroid;
      if (front.dot(a) < -std::cos(kAheadCone) * front.norm()) best = l, to = v;
    });
    if (to == kNone) continue;
    r.bridges[u].emplace_back(to, best);
    r.bridges[to].emplace_back(u, best);
    joined = true;
  }
  return joined;
}

}  // namespace lsys::extract
