// How well one tree's cloud matches another's, in shape rather than point by point: height,
// crown width, and the overlap of their voxels, silhouettes and height profiles.
//
// Percentiles are nearest-rank: the p-th of n sorted values is value[round(p / 100 (n - 1))],
// so it is always one of the values (for fewer than 101 points the 0.5th and 99.5th are the
// minimum and maximum).
//
// Alignment. Each cloud is translated so that its stem foot is at (0, 0, 0), which makes the
// comparison blind to where the clouds lie (their origins drop out). The foot's z is the
// cloud's 0.5th percentile of z, so that a stray point below the tree does not decide it;
// the cloud's height is its 99.5th percentile of z minus the foot's z. The foot's x and y
// are the medians of x and of y over the points of the foot slice, from the foot's z up to
// one voxel of the cloud's own (its height / 25) above it: the bottom of the stem.
//
// Crown width: over the points at least a tenth of the height above the foot (so that the
// stem's foot does not count), the mean over the horizontal directions 0, 45, 90 and 135
// degrees from +x of the extent between the 1st and 99th percentiles of the points projected
// on that direction.
//
// Voxels: the voxel size v is the reference's height / 25; a point p (aligned) is in voxel
// floor(p / v), each axis. iou_3d is |A ∩ B| / |A ∪ B| over the two sets of occupied voxels.
// The silhouettes are the same with square pixels of size v over the projections front (x,
// z), side (y, z) and top (x, y). The height profile of a cloud counts its occupied voxels in
// each band of height v, bands 0 (the foot's) to the highest band of either cloud (the few
// voxels below the foot are left out); profile_correlation is the Pearson correlation of
// the two profiles. Where a profile is constant its correlation is undefined (0 / 0): it is
// 1 when both are (two flat profiles have the same shape, as a profile and its multiple do)
// and 0 when only one is.
#pragma once

#include <cstddef>
#include <string>

#include <Eigen/Core>

#include "lsys/core/error.hpp"
#include "lsys/core/point_cloud.hpp"

namespace lsys::scan {

// A cloud that cannot be compared: empty, or a reference with no height.
struct CompareError : core::InputError {
  using core::InputError::InputError;
};

// The number of voxels over the reference's height: coarse enough that two scans of one tree
// fill the same voxels, fine enough to see its main branches.
inline constexpr double kVoxelsPerHeight = 25;

// What compare_clouds measures of one cloud, in its own units.
struct CloudShape {
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();  // in the cloud's frame (relative to origin)
  double height = 0;
  double crown_width = 0;
  std::size_t points = 0;
};

// The three silhouettes' IoU and their mean.
struct SilhouetteIou {
  double front = 0;  // x z
  double side = 0;   // y z
  double top = 0;    // x y
  double mean = 0;
};

struct CloudComparison {
  double height_ratio = 0;       // other / reference
  double crown_width_ratio = 0;  // other / reference; infinite when the reference has none
  double iou_3d = 0;
  SilhouetteIou silhouette_iou;
  double profile_correlation = 0;
  double reference_height = 0, other_height = 0;
  double reference_width = 0, other_width = 0;
  double voxel = 0;  // reference_height / kVoxelsPerHeight
  std::size_t reference_points = 0, other_points = 0;
};

// The foot, height and crown width of a cloud (see the top of this file). `name` says which
// cloud a CompareError is about. Throws CompareError for an empty cloud.
CloudShape shape_of(const core::PointCloud& cloud, const std::string& name = "the cloud");

// shape_of() of a cloud that can be a reference: one with a height, else a CompareError.
CloudShape reference_shape(const core::PointCloud& cloud, const std::string& name);

// Throws CompareError when either cloud is empty or the reference has no height. The names
// say which cloud an error is about (a file name, say).
CloudComparison compare_clouds(const core::PointCloud& reference, const core::PointCloud& other,
                               const std::string& reference_name = "the reference",
                               const std::string& other_name = "the other cloud");

// {"height_ratio", "crown_width_ratio", "iou_3d", "silhouette_iou": {"front", "side", "top",
// "mean"}, "profile_correlation", "height": {"reference", "other"}, "crown_width":
// {"reference", "other"}, "voxel", "points": {"reference", "other"}}; non-finite numbers
// are null.
std::string to_json(const CloudComparison& c);

}  // namespace lsys::scan
