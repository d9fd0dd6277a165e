// Wood and leaves apart. Leaves hang at the ends of the paths through the tree: over the
// shortest paths from the root (each voxel's parent is its neighbour on its shortest path),
// a voxel's reach beyond is how much farther from the root the paths through it go. Wood
// carries paths on; a leaf ends them. The voxels whose reach beyond is under kTuftLayers
// layers make terminal tufts, each the subtree of a voxel whose parent reaches farther.
// Three kinds of tuft come out of a tree:
// - a twig's end: its points lie along a line;
// - a patch of a branch's surface, which the paths cross sideways: most of its voxels touch
//   the wood around it;
// - leaves, which hang off a twig by their stalks: their points spread off a line, and most
//   of their voxels touch only the tuft.
// A tuft of at least kMinTuftVoxels voxels whose linearity (s1 - s2) / s1 (the standard
// deviations of its points along their principal axes) is under kLinear, and of whose voxels
// fewer than kAttached touch a voxel outside it, is leaves. Measured against the labels of
// `lsys scan --foliage synthetic` (bench/measure_bench): see docs/extractor.md.
#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>

#include "stages.hpp"

namespace lsys::extract {
namespace {

constexpr double kTuftLayers = 2;
constexpr std::size_t kMinTuftVoxels = 3;
constexpr double kLinear = 0.7;
constexpr double kAttached = 0.7;
// Leaves are detected when they hold at least 5% of the points reached.
constexpr double kDetected = 0.05;

// A tuft's points: their count, sum and sum of outer products; its voxels and how many of
// them touch the wood outside it.
struct Tuft {
  double w = 0;
  Eigen::Vector3d s = Eigen::Vector3d::Zero();
  Eigen::Matrix3d ss = Eigen::Matrix3d::Zero();
  std::size_t voxels = 0, touching = 0;
  void add(const Eigen::Vector3d& p) { w += 1, s += p, ss += p * p.transpose(); }
  double linearity() const {
    const Eigen::Vector3d m = s / w;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(ss / w - m * m.transpose(), Eigen::EigenvaluesOnly);
    const double s1 = std::sqrt(std::max(0.0, eig.eigenvalues()(2)));
    const double s2 = std::sqrt(std::max(0.0, eig.eigenvalues()(1)));
    return s1 > 0 ? (s1 - s2) / s1 : 1;
  }
  bool leaves() const {
    return voxels >= kMinTuftVoxels && linearity() < kLinear &&
           static_cast<double>(touching) < kAttached * static_cast<double>(voxels);
  }
};

}  // namespace

LeafSplit separate_leaves(const core::PointCloud& cloud, const Voxels& vox, const Graph& graph,
                          const Reach& r, double interval, Leaves mode,
                          std::vector<char>& removed) {
  LeafSplit out;
  if (mode == Leaves::Keep) return out;
  const std::size_t n = vox.centers.size();
  const std::vector<double>& d = r.dist;
  const auto reached = [&](std::uint32_t i) { return !removed[i] && d[i] != kInf; };
  // The shortest paths' tree: each voxel's nearer neighbour through which it is nearest.
  std::vector<std::uint32_t> parent(n, kNone);
  for (std::uint32_t i = 0; i < n; ++i) {
    if (!reached(i)) continue;
    double best = kInf;
    auto consider = [&](std::uint32_t j, double w) {
      if (reached(j) && d[j] < d[i] && d[j] + w < best) best = d[j] + w, parent[i] = j;
    };
    for (std::uint32_t k = graph.begin[i]; k < graph.begin[i + 1]; ++k)
      consider(graph.to[k], graph.weight[k]);
    for (const auto& [j, w] : r.bridges[i]) consider(j, w);
  }
  std::vector<std::uint32_t> order;
  for (std::uint32_t i = 0; i < n; ++i)
    if (reached(i)) order.push_back(i);
  std::sort(order.begin(), order.end(),
            [&](auto a, auto b) { return d[a] < d[b] || (d[a] == d[b] && a < b); });
  std::vector<double> beyond(n, 0);
  for (std::size_t k = order.size(); k-- > 0;) {
    const std::uint32_t i = order[k], p = parent[i];
    if (p != kNone) beyond[p] = std::max(beyond[p], beyond[i] + d[i] - d[p]);
  }
  // Tufts, each under its root's index, parents first.
  const double tuft = kTuftLayers * interval;
  std::vector<std::uint32_t> root(n, kNone);
  std::vector<Tuft> tufts(n);
  double points = 0;
  for (const std::uint32_t i : order) {
    points += weight(vox, i);
    if (beyond[i] >= tuft) continue;
    const std::uint32_t p = parent[i];
    const std::uint32_t t = root[i] = p != kNone && root[p] != kNone ? root[p] : i;
    ++tufts[t].voxels;
    for (std::uint32_t k = vox.first[i]; k < vox.first[i + 1]; ++k)
      tufts[t].add(cloud.points[vox.order[k]].cast<double>());
  }
  for (const std::uint32_t i : order) {
    if (root[i] == kNone) continue;
    for (std::uint32_t k = graph.begin[i]; k < graph.begin[i + 1]; ++k) {
      const std::uint32_t j = graph.to[k];
      if (reached(j) && root[j] != root[i]) {
        ++tufts[root[i]].touching;
        break;
      }
    }
  }
  std::vector<char> leaf(n, 0);
  for (const std::uint32_t i : order)
    if (root[i] == i) leaf[i] = tufts[i].leaves();
  for (const std::uint32_t i : order)
    if (root[i] != kNone && leaf[root[i]]) {
      out.points += static_cast<std::size_t>(weight(vox, i));
      ++out.voxels;
    }
  out.fraction = points > 0 ? static_cast<double>(out.points) / points : 0;
  out.removed = out.points > 0 && (mode == Leaves::Remove || out.fraction >= kDetected);
  if (out.removed)
    for (const std::uint32_t i : order)
      if (root[i] != kNone && leaf[root[i]]) removed[i] = kLeaf;
  return out;
}

}  // namespace lsys::extract
