// Fitting one branch cross-section: points of a layer's cluster projected on the plane across
// the branch axis. A complete arc gives a closed contour (per-sector median distances, robust
// to range noise): barycenter by Pappus-Guldin (the polygon's centroid) and r = C / 2 pi, as
// the paper does, the radius the sections are compared and twigs pruned by; and the radius
// of the circle of the contour's area, which a branch's volume takes (range noise zig-zags
// the contour, which lengthens its perimeter far more than it grows its area). A partial arc, as
// real scans give, is fitted with a least-squares circle (algebraic, then geometric).
#pragma once

#include <vector>

#include <Eigen/Core>

namespace lsys::extract {

struct Section {
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  double radius = 0;
  double area_radius = 0;  // closed contours: the radius of a circle of the contour's area
  bool closed = false;     // the closed-contour fit (else a circle fit or the fallback)
  bool fitted = false;     // false: too few points or a degenerate arc; center is the centroid
};

// `points` of one cross-section; `axis` a unit vector along the branch.
Section fit_section(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& axis);

// The median of v (its upper middle value when v has an even size), reordering v; v must not
// be empty.
double median(std::vector<double>& v);

// A median absolute deviation times this is the standard deviation, for normal noise: a
// robust scatter.
inline constexpr double kMadToDeviation = 1.4826;

// A cylinder: its axis line (through `point`, along the unit `axis`) and radius.
struct Cylinder {
  Eigen::Vector3d point, axis;
  double radius = 0;
  // The point of the axis line nearest p, and p's distance from the line.
  Eigen::Vector3d foot(const Eigen::Vector3d& p) const {
    return point + (p - point).dot(axis) * axis;
  }
  double distance(const Eigen::Vector3d& p) const {
    const Eigen::Vector3d v = p - point;
    return (v - v.dot(axis) * axis).norm();
  }
};

// Gauss-Newton on the distances of `points` to c's axis line, over its position, direction
// and radius: at most `iterations` steps, each point weighed 1 / sqrt(1 + (d / scale)^2) by
// its distance d off the surface (soft L1: robust to points of something else), or all
// alike when scale is 0. False when a step is not finite or the radius ends not positive.
bool refine_cylinder(const std::vector<Eigen::Vector3d>& points, Cylinder& c, double scale,
                     int iterations);

// A least-squares cylinder through `points` (a short piece of branch): fit_section's circle
// across `axis`, then Gauss-Newton on the points' distances to the axis line, over its
// position, direction and radius. The section is where the axis passes nearest `at`. Keeps
// fit_section's result when that is a closed contour or not fitted, and where the cylinder
// would turn the axis more than 30 degrees or change the radius more than twofold.
Section fit_cylinder(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& axis,
                     const Eigen::Vector3d& at);

}  // namespace lsys::extract
