// Layers and their clusters: each voxel's level (its distance from the root, or its height
// above the root for height slicing) cut into layers of one interval, and the connected parts
// of each layer (over the graph's and the bridges' edges within it), a cross-section each.
// Also the points of a cluster, and the section fitted to them alone.
#include <algorithm>
#include <cmath>

#include "stages.hpp"

namespace lsys::extract {
namespace {

using Vec = Eigen::Vector3d;

// The points a section is fitted to: at most 4096 a cluster (evenly strided), which fit a
// circle as well as all of a trunk's many thousands.
constexpr std::size_t kMaxSectionPoints = 4096;

// A circle needs three points.
constexpr std::size_t kMinSectionPoints = 3;

std::vector<double> levels(const Voxels& vox, const Reach& r, const Plane& ground,
                           Slicing slicing) {
  std::vector<double> level(vox.centers.size());
  for (std::size_t i = 0; i < level.size(); ++i)
    level[i] = slicing == Slicing::Height ? above(ground, vox.centers[i]) - r.zmin : r.dist[i];
  return level;
}

// The pairs of clusters that an edge joins, each cluster's list sorted.
std::vector<std::vector<std::uint32_t>> adjacency(const Graph& graph, const Bridges& bridges,
                                                  const Slices& s) {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < s.layer.size(); ++i)
    if (s.layer[i] >= 0)
      each_edge(graph, bridges, i, [&](std::uint32_t j, double) {
        if (s.layer[j] >= 0 && s.cluster_of[j] != s.cluster_of[i])
          pairs.emplace_back(s.cluster_of[i], s.cluster_of[j]);
      });
  std::sort(pairs.begin(), pairs.end());
  pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
  std::vector<std::vector<std::uint32_t>> adjacent(s.clusters.size());
  for (auto [a, b] : pairs) adjacent[a].push_back(b);
  return adjacent;
}

}  // namespace

void points_of(const PointSource& from, const std::vector<std::uint32_t>& voxels,
               std::vector<Vec>& pts) {
  std::size_t total = 0;
  for (std::uint32_t v : voxels) total += from.vox.first[v + 1] - from.vox.first[v];
  const std::size_t stride = std::max<std::size_t>(1, total / kMaxSectionPoints);
  std::size_t seen = 0;
  for (std::uint32_t v : voxels)
    for (std::uint32_t q = from.vox.first[v]; q < from.vox.first[v + 1]; ++q, ++seen)
      if (seen % stride == 0 && from.level[v] - from.layer[v] * from.interval <= from.thickness)
        pts.push_back(from.cloud.points[from.vox.order[q]].cast<double>());
}

Slices cluster_layers(const Voxels& vox, const Graph& graph, const Reach& r, const Plane& ground,
                      double interval, Slicing slicing, const std::vector<char>& removed) {
  const std::size_t n = vox.centers.size();
  Slices s;
  s.level = levels(vox, r, ground, slicing);
  s.layer.assign(n, -1);
  for (std::size_t i = 0; i < n; ++i)
    if (!removed[i]) s.layer[i] = static_cast<int>(std::floor(s.level[i] / interval));
  UnionFind uf(n);
  for (std::uint32_t i = 0; i < n; ++i)
    if (s.layer[i] >= 0)
      each_edge(graph, r.bridges, i, [&](std::uint32_t j, double) {
        if (s.layer[j] == s.layer[i]) uf.unite(i, j);
      });
  s.cluster_of.assign(n, kNone);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (s.layer[i] < 0) continue;
    const std::uint32_t root = uf.find(i);
    if (s.cluster_of[root] == kNone) {
      s.cluster_of[root] = static_cast<std::uint32_t>(s.clusters.size());
      s.clusters.push_back({s.layer[i], {}, Vec::Zero(), kNone, {}});
    }
    s.cluster_of[i] = s.cluster_of[root];
    s.clusters[s.cluster_of[i]].voxels.push_back(i);
  }
  for (auto& c : s.clusters) recentre(vox, c);
  s.adjacent = adjacency(graph, r.bridges, s);
  return s;
}

std::size_t layer_count(const Slices& s) {
  int layers = 0;
  for (const auto& c : s.clusters) layers = std::max(layers, c.layer + 1);
  return static_cast<std::size_t>(layers);
}

void recentre(const Voxels& vox, Cluster& c) {
  c.centroid = Vec::Zero();
  double w = 0;
  for (std::uint32_t v : c.voxels)
    c.centroid += weight(vox, v) * vox.centers[v], w += weight(vox, v);
  c.centroid /= w;
}

Section fit_alone(const PointSource& from, const std::vector<std::uint32_t>& voxels,
                  const Vec& axis) {
  std::vector<Vec> pts;
  points_of(from, voxels, pts);
  if (pts.size() < kMinSectionPoints)
    for (std::uint32_t v : voxels) pts.push_back(from.vox.centers[v]);
  return fit_section(pts, axis);
}

}  // namespace lsys::extract
