// The skeletonizer's graph (see graph.hpp): the neighbourhood graph over the voxels, its
// edges reweighed along thick stems' axes, and shortest paths over it.
#include "graph.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <span>
#include <tuple>

#include <Eigen/Eigenvalues>

#include "grid.hpp"

namespace lsys::extract {
namespace {

using Vec = Eigen::Vector3d;

// A voxel with fewer neighbours than this within the radius (a thin twig, far from the
// scanner) is also joined to its 4 nearest within the reach: a line of points holds together.
constexpr std::size_t kSparse = 4;

// An edge along a stem's axis weighs its length as if the stem were shrunk across its axis
// five times (see follow_axes).
constexpr double kAcross = 0.2;
// A surface patch: at least 4 neighbours, spread in two directions (the smallest eigenvalue
// under a quarter of the middle one) and not along a line (the middle one over a quarter of
// the largest).
constexpr std::size_t kPatchNeighbours = 4;
constexpr double kFlat = 0.25;
constexpr double kNotLine = 0.25;
// An axis from the normals of at least 8 surface voxels, which turn around it: the least
// aligned direction clearly so (its eigenvalue under 0.3 of the next).
constexpr int kAxisNormals = 8;
constexpr double kAxisClear = 0.3;
// Two voxels lie on the same stem when their axes agree within about 25 degrees.
constexpr double kSameAxis = 0.9;

}  // namespace

Graph neighbourhood(const Voxels& v, double r, double reach, unsigned threads) {
  const std::vector<Vec>& pts = v.centers;
  using List = std::vector<std::pair<std::uint32_t, float>>;
  std::vector<List> lists(pts.size());
  auto weight = [&](std::size_t i, std::uint32_t j) {
    return static_cast<float>((v.cells[i] - v.cells[j]).norm());
  };
  {
    const Grid grid(pts, r);
    core::parallel_chunks(pts.size(), threads, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i)
        grid.within(pts[i], r, [&](std::uint32_t j, double) {
          if (j != i) lists[i].emplace_back(j, weight(i, j));
        });
    });
  }
  if (reach > r) {
    const Grid grid(pts, reach);
    std::vector<List> extra(pts.size());
    core::parallel_chunks(pts.size(), threads, [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) {
        if (lists[i].size() >= kSparse) continue;
        List& near = extra[i];
        grid.within(pts[i], reach, [&](std::uint32_t j, double) {
          if (j != i) near.emplace_back(j, weight(i, j));
        });
        const std::size_t k = std::min(kSparse, near.size());
        std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(k), near.end(),
                          [](const auto& x, const auto& y) {
                            return std::tie(x.second, x.first) < std::tie(y.second, y.first);
                          });
        near.resize(k);
      }
    });
    for (std::uint32_t i = 0; i < pts.size(); ++i)
      for (auto [j, w] : extra[i]) lists[i].emplace_back(j, w), lists[j].emplace_back(i, w);
  }
  Graph g;
  g.begin.assign(pts.size() + 1, 0);
  for (std::size_t i = 0; i < pts.size(); ++i) {
    std::sort(lists[i].begin(), lists[i].end());
    lists[i].erase(std::unique(lists[i].begin(), lists[i].end()), lists[i].end());
    g.begin[i + 1] = g.begin[i] + static_cast<std::uint32_t>(lists[i].size());
  }
  g.to.reserve(g.begin.back());
  g.weight.reserve(g.begin.back());
  for (auto& l : lists)
    for (auto [j, w] : l) g.to.push_back(j), g.weight.push_back(w);
  return g;
}

void follow_axes(Graph& g, const Voxels& v, unsigned threads) {
  using Eigen::Matrix3d;
  const std::size_t n = v.centers.size();
  auto neighbours = [&](std::size_t i) {
    return std::span(g.to.data() + g.begin[i], g.to.data() + g.begin[i + 1]);
  };
  // The normal of each surface voxel: its neighbourhood spreads in two directions, not one.
  std::vector<Vec> normal(n, Vec::Zero());
  core::parallel_chunks(n, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      if (g.degree(i) < kPatchNeighbours) continue;
      Vec mean = v.centers[i];
      for (std::uint32_t j : neighbours(i)) mean += v.centers[j];
      mean /= static_cast<double>(g.degree(i) + 1);
      Matrix3d cov = (v.centers[i] - mean) * (v.centers[i] - mean).transpose();
      for (std::uint32_t j : neighbours(i))
        cov += (v.centers[j] - mean) * (v.centers[j] - mean).transpose();
      Eigen::SelfAdjointEigenSolver<Matrix3d> eig;
      eig.computeDirect(cov);
      const Vec& l = eig.eigenvalues();
      if (l(0) < kFlat * l(1) && l(1) > kNotLine * l(2)) normal[i] = eig.eigenvectors().col(0);
    }
  });
  // The axis: least aligned with the normals of the voxel and of its neighbours two edges
  // out (summed over paths), where they turn around it (a surface that curves one way only).
  std::vector<Eigen::Matrix3f> near(n, Eigen::Matrix3f::Zero());
  std::vector<int> count(n, 0);
  core::parallel_chunks(n, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      if (normal[i].isZero()) continue;
      Eigen::Matrix3d m = normal[i] * normal[i].transpose();
      count[i] = 1;
      for (std::uint32_t j : neighbours(i))
        if (!normal[j].isZero()) m += normal[j] * normal[j].transpose(), ++count[i];
      near[i] = m.cast<float>();
    }
  });
  std::vector<Vec> axis(n, Vec::Zero());
  core::parallel_chunks(n, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      if (normal[i].isZero()) continue;
      Matrix3d m = normal[i] * normal[i].transpose();
      int total = 1;
      for (std::uint32_t j : neighbours(i))
        if (count[j] > 0) m += near[j].cast<double>(), total += count[j];
      if (total < kAxisNormals) continue;
      Eigen::SelfAdjointEigenSolver<Matrix3d> eig;
      eig.computeDirect(m);
      if (eig.eigenvalues()(0) < kAxisClear * eig.eigenvalues()(1))
        axis[i] = eig.eigenvectors().col(0);
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    if (axis[i].isZero()) continue;
    for (std::uint32_t k = g.begin[i]; k < g.begin[i + 1]; ++k) {
      const Vec& other = axis[g.to[k]];
      const double c = axis[i].dot(other);
      if (other.isZero() || std::abs(c) < kSameAxis) continue;
      const Vec t = (c > 0 ? Vec(axis[i] + other) : Vec(axis[i] - other)).normalized();
      const Vec d = v.cells[g.to[k]] - v.cells[i];
      const double along = d.dot(t);
      const double across2 = std::max(0.0, d.squaredNorm() - along * along);
      g.weight[k] = static_cast<float>(std::sqrt(along * along + kAcross * kAcross * across2));
    }
  }
}

std::vector<double> dijkstra(
    const Graph& g, const std::vector<std::vector<std::pair<std::uint32_t, double>>>& bridges,
    const std::vector<std::pair<std::uint32_t, double>>& sources,
    const std::vector<char>& removed) {
  std::vector<double> dist(g.begin.size() - 1, kInf);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (auto [s, d] : sources)
    if (d < dist[s]) dist[s] = d, queue.emplace(d, s);
  auto relax = [&](std::uint32_t j, double d) {
    if (!removed[j] && d < dist[j]) dist[j] = d, queue.emplace(d, j);
  };
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > dist[i]) continue;
    for (std::uint32_t k = g.begin[i]; k < g.begin[i + 1]; ++k) relax(g.to[k], d + g.weight[k]);
    for (auto [j, w] : bridges[i]) relax(j, d + w);
  }
  return dist;
}

}  // namespace lsys::extract
