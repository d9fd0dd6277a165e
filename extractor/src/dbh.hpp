// The stem's diameter as foresters take it: at breast height above the stem's foot, or half
// a metre above the top of a buttress that reaches into breast height, moved up past a bulge
// at the point of measurement; from a profile of circles fitted to thin slices of the stem.
#pragma once

#include "axes.hpp"
#include "lsys/core/point_cloud.hpp"
#include "lsys/extractor/measure.hpp"

namespace lsys::extract {

// The profile's and the rule's constants, for the report's method strings.
inline constexpr double kDbhSlice = 0.05;      // half the thickness of a slice
inline constexpr double kAboveButtress = 0.5;  // the point of measurement above a buttress
inline constexpr double kSwell = 0.1;  // wider than the stem's taper by this share: irregular

// Fills m.dbh, dbh_residual, dbh_points, dbh_height and buttress.
void measure_dbh(const Tree& tree, const core::PointCloud& cloud, const Axis& stem,
                 Measurements& m);

}  // namespace lsys::extract
