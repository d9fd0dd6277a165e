// The first stage: the scales the skeletonizer works at, and the cloud downsampled to voxels.
#include <algorithm>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "graph.hpp"
#include "grid.hpp"
#include "stages.hpp"

namespace lsys::extract {
namespace {

using Vec = Eigen::Vector3d;

// The layer interval: at least 5 spacings, so that a layer's cross-section holds a ring of
// points, and at most 300 layers over the tree's extent (its height, or half its diagonal for
// a wide cloud), which is fine enough for any branch the scan resolves.
constexpr double kMinLayerSpacings = 5;
constexpr double kMaxLayers = 300;
// The voxel: 4 a layer, so that a layer's clusters are connected over several voxels, and no
// less than half a spacing, below which voxels hold single points.
constexpr double kVoxelsPerLayer = 4;
constexpr double kMinVoxelSpacings = 0.5;
// The graph's radius: 2 voxels and 2.5 spacings, so that neighbouring voxels across a gap
// between scan lines are joined, and no more than a layer (or 2 voxels), so that an edge
// skips no layer.
constexpr double kRadiusVoxels = 2;
constexpr double kRadiusSpacings = 2.5;

// Point sampling for the spacing estimate: at most 100 000 points, every 7th queried, on a
// grid from a 2000th of the extent (at least a micrometre) doubled up to 20 times until
// three quarters of the queries find a neighbour.
constexpr std::size_t kSpacingSample = 100000;
constexpr std::size_t kSpacingQueryStride = 7;
constexpr double kFirstCellFraction = 2000;
constexpr double kMinCell = 1e-6;
constexpr int kCellDoublings = 20;
constexpr std::size_t kFoundQuarters = 3;

}  // namespace

Scales choose_scales(const core::PointCloud& cloud, const Options& o) {
  Eigen::Vector3f lo = cloud.points[0], hi = lo;
  for (const auto& p : cloud.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  const double height = hi.z() - lo.z(), size = (hi - lo).cast<double>().norm();
  if (!(size > 0)) throw core::CloudError("all points are at the same position");
  Scales s;
  s.spacing = point_spacing(cloud);
  s.interval = o.interval > 0 ? o.interval
                              : std::max(kMinLayerSpacings * s.spacing,
                                         std::max(height, size / 2) / kMaxLayers);
  s.voxel =
      o.voxel > 0 ? o.voxel : std::max(s.interval / kVoxelsPerLayer, s.spacing * kMinVoxelSpacings);
  s.radius = std::max(kRadiusVoxels * s.voxel, kRadiusSpacings * s.spacing);
  s.radius = std::min(s.radius, std::max(s.interval, kRadiusVoxels * s.voxel));
  s.thickness = o.thickness > 0 ? std::min(o.thickness, s.interval) : s.interval;
  return s;
}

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
  const std::size_t stride = std::max<std::size_t>(1, n / kSpacingSample);
  std::vector<Vec> sample;
  for (std::size_t i = 0; i < n; i += stride) sample.push_back(cloud.points[i].cast<double>());
  Eigen::Vector3d lo = sample[0], hi = sample[0];
  for (const auto& p : sample) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
  double cell = std::max((hi - lo).norm() / kFirstCellFraction, kMinCell);
  for (int attempt = 0; attempt < kCellDoublings; ++attempt, cell *= 2) {
    const Grid grid(sample, cell);
    std::vector<double> nearest;
    for (std::size_t i = 0; i < sample.size(); i += kSpacingQueryStride) {
      double best = kInf;
      grid.within(sample[i], cell, [&](std::uint32_t j, double d2) {
        if (j != i && d2 > 0) best = std::min(best, d2);
      });
      if (best < kInf) nearest.push_back(std::sqrt(best));
    }
    if (nearest.size() * 4 <
        (sample.size() + kSpacingQueryStride - 1) / kSpacingQueryStride * kFoundQuarters)
      continue;
    std::nth_element(nearest.begin(), nearest.begin() + nearest.size() / 2, nearest.end());
    return nearest[nearest.size() / 2] / std::sqrt(static_cast<double>(stride));
  }
  return cell;
}

}  // namespace lsys::extract
