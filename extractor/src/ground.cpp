// A scan of a standing tree often holds the ground around its foot: left in, the lowest layer
// is a patch of ground metres wide, the root a cross-section of it, and the stem grows out of
// the ground's far side. The lowest voxels (one layer) spread like the ground when their
// horizontal extent (twice the larger principal deviation in x, y: a disc's radius) reaches a
// tenth of the cloud's height, where a stem's foot is a few hundredths. Then a plane is
// fitted to the lowest voxel of each column (cells of 4 voxels; those within a tenth of the
// height of the lowest point): least squares over the columns within `tol` of the last
// plane, from the horizontal one through the lowest point and a tenth of the height, ten
// times, each time with `tol` 3 robust deviations (1.4826 median absolute residuals) of the
// columns it kept, at least 2 voxels. If that plane is near level (within 30 degrees), every
// voxel less than 2 `tol` above it is ground (the columns' lowest voxels lie below the
// ground's middle), and heights are measured from it from then on: the root is the stem's
// lowest cross-section above the ground, where a slope leaves the cloud's lowest point far
// from the foot.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <unordered_map>

#include <Eigen/Dense>

#include "grid.hpp"
#include "stages.hpp"

namespace lsys::extract {
namespace {

using Vec = Eigen::Vector3d;

// The ground spreads a tenth of the height or more; a stem's foot a few hundredths.
constexpr double kSpread = 0.1;
// A disc's radius in principal deviations of its points.
constexpr double kDiscDeviations = 2;
// A plane needs three points.
constexpr std::size_t kMinPlanePoints = 3;
// Columns of 4 by 4 voxels: each holds a piece of ground, not only of the stem's foot.
constexpr int kColumnVoxels = 4;
// The columns' lowest voxels within a tenth of the height of the lowest point, where the
// ground of a slope around the foot lies; the first plane's tolerance as much.
constexpr double kBand = 0.1;
// Refits of the plane: the columns kept settle within a few.
constexpr int kPlaneIterations = 10;
// The tolerance: 3 robust deviations (kMadToDeviation median absolute residuals), no less
// than 2 voxels (the lattice's own scatter).
constexpr double kTolDeviations = 3;
constexpr double kMinTolVoxels = 2;
// Steeper than 30 degrees, the plane is no ground (a wall, a slope of rock, the stem itself).
constexpr double kMaxSlope = std::numbers::pi / 6;
// Ground: less than 2 tolerances above the plane, which runs below the ground's middle.
constexpr double kGroundTols = 2;

}  // namespace

Plane remove_ground(const Voxels& vox, double interval, double voxel, std::vector<char>& removed) {
  const std::size_t n = vox.centers.size();
  double z0 = kInf, top = -kInf;
  for (std::size_t i = 0; i < n; ++i)
    if (!removed[i]) z0 = std::min(z0, vox.centers[i].z()), top = std::max(top, vox.centers[i].z());
  if (z0 == kInf) return Plane::Zero();
  const double height = top - z0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> base;
  for (std::size_t i = 0; i < n; ++i)
    if (!removed[i] && vox.centers[i].z() < z0 + interval)
      base.push_back(vox.centers[i].head<2>()), mean += base.back();
  if (base.size() < kMinPlanePoints) return Plane::Zero();
  mean /= static_cast<double>(base.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : base) cov += (p - mean) * (p - mean).transpose();
  cov /= static_cast<double>(base.size());
  if (kDiscDeviations * std::sqrt(std::max(0.0, cov.eigenvalues().real().maxCoeff())) <
      kSpread * height)
    return Plane::Zero();
  std::unordered_map<std::uint64_t, Vec> lowest;  // by column
  for (std::size_t i = 0; i < n; ++i) {
    const Vec& c = vox.centers[i];
    if (removed[i] || c.z() >= z0 + kBand * height) continue;
    const Eigen::Vector3i column = (vox.cells[i] / voxel).array().round().cast<int>() /
                                   kColumnVoxels * Eigen::Array3i(1, 1, 0);
    auto [it, added] = lowest.try_emplace(Grid::key(column), c);
    if (!added && c.z() < it->second.z()) it->second = c;
  }
  Vec plane(0, 0, z0);
  double tol = kBand * height;
  std::vector<double> deviations;
  for (int it = 0; it < kPlaneIterations; ++it) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    std::size_t used = 0;
    for (const auto& entry : lowest) {
      const Vec& c = entry.second;
      if (std::abs(above(plane, c)) >= tol) continue;
      const Vec row(c.x(), c.y(), 1);
      A += row * row.transpose(), b += row * c.z(), ++used;
    }
    if (used < kMinPlanePoints) return Plane::Zero();
    const Eigen::Vector3d next = A.ldlt().solve(b);
    if (!next.allFinite()) return Plane::Zero();
    plane = next;
    deviations.clear();
    for (const auto& entry : lowest)
      if (const double r = above(plane, entry.second); std::abs(r) < tol)
        deviations.push_back(std::abs(r));
    if (deviations.empty()) return Plane::Zero();
    tol = std::max(kTolDeviations * kMadToDeviation * median(deviations), kMinTolVoxels * voxel);
  }
  if (Vec(-plane.x(), -plane.y(), 1).normalized().z() < std::cos(kMaxSlope)) return Plane::Zero();
  for (std::size_t i = 0; i < n; ++i)
    if (!removed[i] && above(plane, vox.centers[i]) < kGroundTols * tol) removed[i] = kGround;
  return plane;
}

}  // namespace lsys::extract
