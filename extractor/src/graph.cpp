// The skeletonizer's graph (see graph.hpp).
#include "graph.hpp"

#include <algorithm>
#include <cmath>
#include <queue>
#include <span>
#include <tuple>

#include <fmt/format.h>
#include <Eigen/Eigenvalues>

#include "grid.hpp"

namespace lsys::extract {
namespace {

using Vec = Eigen::Vector3d;

constexpr std::size_t kSparse = 4;  // see neighbourhood()

constexpr double kAcross = 0.2;  // see follow_axes()

}  // namespace

Voxels voxelize(const core::PointCloud& cloud, double size, unsigned threads) {
  const std::size_t n = cloud.points.size();
  Eigen::Vector3f min = Eigen::Vector3f::Constant(std::numeric_limits<float>::infinity());
  for (const auto& p : cloud.points) min = min.cwiseMin(p);
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(n);
  bool too_large = false;
  core::parallel_chunks(n, threads, [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const Eigen::Vector3d c = ((cloud.points[i] - min).cast<double>() / size).array().floor();
      if ((c.array() >= (1 << Grid::kBits)).any()) too_large = true;
      const Eigen::Vector3i k = c.cwiseMin((1 << Grid::kBits) - 1).cast<int>();
      keyed[i] = {Grid::key(k), static_cast<std::uint32_t>(i)};
    }
  });
  if (too_large)
    throw core::CloudError(fmt::format("the cloud spans more than 2^21 voxels of {} across", size));
  std::sort(keyed.begin(), keyed.end());
  Voxels v;
  v.order.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    v.order[i] = keyed[i].second;
    if (i == 0 || keyed[i].first != keyed[i - 1].first) {
      v.first.push_back(static_cast<std::uint32_t>(i));
      v.centers.push_back(Vec::Zero());
      v.cells.push_back(size * Grid::cell_of(keyed[i].first).cast<double>());
    }
    v.centers.back() += cloud.points[keyed[i].second].cast<double>();
  }
  v.first.push_back(static_cast<std::uint32_t>(n));
  for (std::size_t i = 0; i < v.centers.size(); ++i)
    v.centers[i] /= static_cast<double>(v.first[i + 1] - v.first[i]);
  return v;
}

double point_spacing(const core::PointCloud& cloud) {
  const std::size_t n = cloud.points.size();
  const std::size_t stride = std::max<std::size_t>(1, n / 100000);
  std::vector<Vec> sample;
  for (std::size_t i = 0; i < n; i += stride) sample.push_back(cloud.points[i].cast<double>());
  Eigen::Vector3d lo = sample[0], hi = sample[0];
  for (const auto& p : sample) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  double cell = std::max((hi - lo).norm() / 2000, 1e-6);
  for (int attempt = 0; attempt < 20; ++attempt, cell *= 2) {
    const Grid grid(sample, cell);
    std::vector<double> nearest;
    for (std::size_t i = 0; i < sample.size(); i += 7) {
      double best = kInf;
      grid.within(sample[i], cell, [&](std::uint32_t j, double d2) {
        if (j != i && d2 > 0) best = std::min(best, d2);
      });
      if (best < kInf) nearest.push_back(std::sqrt(best));
    }
    if (nearest.size() * 4 < (sample.size() + 6) / 7 * 3) continue;
    std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
    return nearest[nearest.size() / 2] / std::sqrt(static_cast<double>(stride));
  }
  return cell;
}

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
      if (g.degree(i) < 4) continue;
      Vec mean = v.centers[i];
      for (std::uint32_t j : neighbours(i)) mean += v.centers[j];
      mean /= static_cast<double>(g.degree(i) + 1);
      Matrix3d cov = (v.centers[i] - mean) * (v.centers[i] - mean).transpose();
      for (std::uint32_t j : neighbours(i))
        cov += (v.centers[j] - mean) * (v.centers[j] - mean).transpose();
      Eigen::SelfAdjointEigenSolver<Matrix3d> eig;
      eig.computeDirect(cov);
      const Vec& l = eig.eigenvalues();
      if (l(0) < 0.25 * l(1) && l(1) > 0.25 * l(2)) normal[i] = eig.eigenvectors().col(0);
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
      if (total < 8) continue;
      Eigen::SelfAdjointEigenSolver<Matrix3d> eig;
      eig.computeDirect(m);
      if (eig.eigenvalues()(0) < 0.3 * eig.eigenvalues()(1)) axis[i] = eig.eigenvectors().col(0);
    }
  });
  for (std::size_t i = 0; i < n; ++i) {
    if (axis[i].isZero()) continue;
    for (std::uint32_t k = g.begin[i]; k < g.begin[i + 1]; ++k) {
      const Vec& other = axis[g.to[k]];
      const double c = axis[i].dot(other);
      if (other.isZero() || std::abs(c) < 0.9) continue;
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
