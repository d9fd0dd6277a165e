// Comparing a skeleton with a reference ("truth"): coverage, distances, radii and forks.
// Both skeletons are resampled every tol / 2; distances are from a sample to the nearest
// point of the other skeleton's edges (exact point-to-segment distances).
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string>

#include "lsys/skeleton/skeleton.hpp"

namespace lsys::skeleton {

// Fork types by number of children: Y (2), K (3), N (4 or more).
enum class ForkType { Y = 0, K = 1, N = 2 };
inline constexpr std::array<const char*, 3> kForkTypeNames = {"Y", "K", "N"};

struct DiameterClass {
  std::string name;              // "<2cm", "2-5cm", "5-10cm", "10-20cm", ">=20cm"
  std::size_t count = 0;         // matched truth samples in the class
  std::optional<double> median;  // median relative radius error; empty when count is 0
};

struct Comparison {
  double tolerance = 0;
  // Fraction of the truth's length within tolerance of the other skeleton, and converse.
  // 1 when the skeleton measured has no length.
  double recall = 0;
  double precision = 0;
  // Mean of the two directions' length-weighted mean distances; max of their maxima.
  double chamfer = 0;
  double hausdorff = 0;
  // |r_other - r_truth| / r_truth over truth samples within tolerance (r_truth > 0), with
  // r_other at the nearest point. Classes by truth diameter (files' units
  // taken as metres).
  std::optional<double> radius_median;
  std::array<DiameterClass, 5> by_diameter;
  // Forks matched one to one (greedily, nearest pairs first) within tolerance, or within the
  // truth fork's radius where that is larger (the fork of a thick axis is a region as wide). 1 when
  // the side measured has no forks.
  double fork_recall = 0;
  double fork_precision = 0;
  std::size_t truth_forks = 0;
  std::size_t other_forks = 0;
  std::size_t matched_forks = 0;
  // fork_confusion[truth type][other type] over matched pairs.
  std::array<std::array<std::size_t, 3>, 3> fork_confusion{};
  // The median radius error over the truth samples at least as thick as the length-weighted
  // median truth radius (the thicker half of the tree by length).
  std::optional<double> radius_median_thicker_half;
  // The same recall and fork recall restricted to the truth's thick branches: samples of
  // edges whose child node has a diameter of at least min_diameter (the segment's), and forks with
  // at least two such child edges. Equal to recall and fork_recall when min_diameter is 0.
  double min_diameter = 0;
  double thick_recall = 0;
  double thick_fork_recall = 0;
  std::size_t thick_truth_forks = 0;
  double length_ratio = 0;  // total length other / truth (infinite when truth has none)
  std::size_t truth_nodes = 0;
  std::size_t other_nodes = 0;
};

// Throws SkeletonError when tol is not a positive number, or on an invalid skeleton. `radii`
// reads both skeletons' radii.
Comparison compare(const core::Skeleton& truth, const core::Skeleton& other, double tol,
                   double min_diameter = 0, core::Radii radii = core::Radii::Segment);

// {"tolerance", "recall", "precision", "chamfer", "hausdorff", "radius_error": {"median",
// "thicker_half", "by_diameter": [{"class", "count", "median"}]}, "fork_recall",
// "fork_precision", "fork_confusion": {"Y": {"Y", "K", "N"}, ...}, "thick": {"min_diameter",
// "recall", "fork_recall", "truth_forks"}, "length_ratio", "nodes": {"truth", "other"}};
// missing medians and non-finite numbers are null.
std::string to_json(const Comparison& c);

ForkType fork_type(std::size_t children);

}  // namespace lsys::skeleton
