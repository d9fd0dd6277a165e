// A uniform grid over points for fixed-radius neighbour queries, and a deterministic parallel
// loop. Cells are keyed by 21 bits per axis; points are kept sorted by cell.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <numeric>
#include <unordered_map>
#include <utility>
#include <vector>
#include "lsys/core/parallel.hpp"

#include <Eigen/Core>

#include "lsys/core/point_cloud.hpp"

namespace lsys::extract {

class Grid {
 public:
  static constexpr int kBits = 21;

  // `points` must outlive the grid. Throws core::CloudError when the extent needs more cells per
  // axis than the key holds.
  Grid(const std::vector<Eigen::Vector3d>& points, double cell) : points_(points), cell_(cell) {
    min_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
    for (const auto& p : points) min_ = min_.cwiseMin(p);
    std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(points.size());
    for (std::size_t i = 0; i < points.size(); ++i)
      keyed[i] = {key(coords(points[i])), static_cast<std::uint32_t>(i)};
    std::sort(keyed.begin(), keyed.end());
    order_.resize(keyed.size());
    for (std::size_t i = 0; i < keyed.size(); ++i) {
      order_[i] = keyed[i].second;
      if (i == 0 || keyed[i].first != keyed[i - 1].first)
        cells_[keyed[i].first] = {static_cast<std::uint32_t>(i), static_cast<std::uint32_t>(i)};
      cells_[keyed[i].first].second = static_cast<std::uint32_t>(i + 1);
    }
  }

  double cell() const { return cell_; }

  // The key of cell c (each coordinate in [0, 2^kBits)), and back.
  static std::uint64_t key(const Eigen::Vector3i& c) {
    return (static_cast<std::uint64_t>(c.x()) << (2 * kBits)) |
           (static_cast<std::uint64_t>(c.y()) << kBits) | static_cast<std::uint64_t>(c.z());
  }
  static Eigen::Vector3i cell_of(std::uint64_t key) {
    constexpr std::uint64_t mask = (1u << kBits) - 1;
    return {static_cast<int>(key >> (2 * kBits)), static_cast<int>((key >> kBits) & mask),
            static_cast<int>(key & mask)};
  }

  // Calls f(index, squared distance) for every point within r (r <= cell) of q.
  template <class F>
  void within(const Eigen::Vector3d& q, double r, F&& f) const {
    const Eigen::Vector3i c = coords(q);
    const double r2 = r * r;
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy)
        for (int dz = -1; dz <= 1; ++dz) {
          const Eigen::Vector3i n = c + Eigen::Vector3i(dx, dy, dz);
          if ((n.array() < 0).any() || (n.array() >= (1 << kBits)).any()) continue;
          auto it = cells_.find(key(n));
          if (it == cells_.end()) continue;
          for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
            const std::uint32_t i = order_[k];
            const double d2 = (points_[i] - q).squaredNorm();
            if (d2 <= r2) f(i, d2);
          }
        }
  }

 private:
  Eigen::Vector3i coords(const Eigen::Vector3d& p) const {
    Eigen::Vector3d c = ((p - min_) / cell_).array().floor();
    if ((c.array() >= (1 << kBits)).any())
      throw core::CloudError("the cloud is too large for a grid of " + std::to_string(cell_) +
                             " (more than 2^21 cells across)");
    return c.cast<int>();
  }

  const std::vector<Eigen::Vector3d>& points_;
  double cell_;
  Eigen::Vector3d min_;
  std::vector<std::uint32_t> order_;
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;
};

}  // namespace lsys::extract
