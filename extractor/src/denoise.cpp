// Noise removal: isolated voxels, and fragments that no short gap joins to the tree. Each
// fragment not reached from the root gets a bridge across the gap (an occlusion) to the part
// reached; what no bridge reaches is noise.
#include <cmath>
#include <tuple>

#include "grid.hpp"
#include "stages.hpp"

namespace lsys::extract {
namespace {

// A voxel with fewer neighbours than this is an isolated point: a stray return, not a surface.
constexpr std::size_t kMinDegree = 2;

// Each round bridges every fragment within a gap of what is reached; a chain of fragments
// longer than this many gaps is clutter, not a branch of the tree.
constexpr int kBridgeRounds = 16;

}  // namespace

std::vector<char> isolated(const Graph& graph) {
  const std::size_t n = graph.begin.size() - 1;
  std::vector<char> removed(n, kKept);
  for (std::size_t i = 0; i < n; ++i) removed[i] = graph.degree(i) < kMinDegree;
  return removed;
}

Reached reached_voxels(const Voxels& vox, const std::vector<double>& dist) {
  Reached r;
  for (std::uint32_t i = 0; i < vox.centers.size(); ++i)
    if (dist[i] < kInf) r.centers.push_back(vox.centers[i]), r.ids.push_back(i);
  return r;
}

void reach(const Voxels& vox, const Graph& graph, double interval, Reach& r,
           std::vector<char>& removed) {
  const std::size_t n = vox.centers.size();
  const double gap = kMaxGapLayers * interval;
  for (int round = 0; round < kBridgeRounds; ++round) {
    r.dist = dijkstra(graph, r.bridges, r.sources, removed);
    const Reached reached = reached_voxels(vox, r.dist);
    const Grid grid(reached.centers, gap);
    // The nearest reached voxel of every unreached fragment.
    UnionFind frag(n);
    for (std::uint32_t i = 0; i < n; ++i)
      if (!removed[i] && r.dist[i] == kInf)
        for (std::uint32_t k = graph.begin[i]; k < graph.begin[i + 1]; ++k)
          if (!removed[graph.to[k]]) frag.unite(i, graph.to[k]);
    std::vector<std::tuple<double, std::uint32_t, std::uint32_t>> best(n, {kInf, 0, 0});
    for (std::uint32_t i = 0; i < n; ++i) {
      if (removed[i] || r.dist[i] < kInf) continue;
      auto& b = best[frag.find(i)];
      grid.within(vox.centers[i], gap, [&](std::uint32_t j, double d2) {
        if (d2 < std::get<0>(b)) b = {d2, i, reached.ids[j]};
      });
    }
    bool joined = false;
    for (const auto& [d2, from, to] : best)
      if (d2 < kInf) {
        const double d = std::sqrt(d2);
        r.bridges[from].emplace_back(to, d);
        r.bridges[to].emplace_back(from, d);
        joined = true;
      }
    if (!joined) break;
  }
  for (std::size_t i = 0; i < n; ++i)
    if (r.dist[i] == kInf && !removed[i]) removed[i] = kNoise;
}

PointCounts count_points(const Voxels& vox, const std::vector<char>& removed) {
  PointCounts c;
  for (std::size_t i = 0; i < vox.centers.size(); ++i) {
    const auto w = static_cast<std::size_t>(weight(vox, static_cast<std::uint32_t>(i)));
    (removed[i] == kGround ? c.ground
     : removed[i] == kLeaf ? c.leaves
     : removed[i]          ? c.noise
                           : c.kept) += w;
  }
  return c;
}

std::vector<std::uint32_t> points_marked(const Voxels& vox, const std::vector<char>& removed,
                                         char mark) {
  std::vector<std::uint32_t> kept;
  for (std::size_t v = 0; v < vox.centers.size(); ++v)
    if (removed[v] == mark)
      kept.insert(kept.end(), vox.order.begin() + vox.first[v],
                  vox.order.begin() + vox.first[v + 1]);
  return kept;
}

}  // namespace lsys::extract
