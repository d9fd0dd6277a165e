// A measured tree as axes: at every fork the main child (the one that carries the most branch
// length, then the straightest) continues its parent's axis and the others start new ones.
// Axis 0 is the stem, from the root along the main children to a tip; an axis's order is its
// parent's plus one. Positions are relative to the root, where a grammar grows from.
#pragma once

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "lsys/extractor/tree.hpp"

namespace lsys::extract {

struct Axis {
  std::ptrdiff_t parent = -1;           // index in the axes; -1 for the stem
  int order = 0;                        // 0 for the stem
  double position = 0;                  // arc length on the parent where it starts
  std::vector<Eigen::Vector3d> points;  // its skeleton nodes, relative to the root
  std::vector<double> arc;              // arc length at each point, from 0
  std::vector<double> radius;           // radius at each point (its incoming segment's)
  std::vector<std::size_t> nodes;       // the skeleton node of each point
  double carried = 0;                   // its length and its descendants'
  std::vector<std::size_t> children;    // axes that start on it, by position
  std::size_t origin = 0;               // split_axes: the axis it is a piece of

  double length() const { return arc.back(); }
};

// The tree's axes, parents before children. Throws core::InputError when it has no segment.
std::vector<Axis> axes_of(const Tree& tree);

// The arc that fits a part of an axis (points i to j) best: through its ends, its points
// offset from the chord by sagitta * 4t(1 - t) toward `side` (a unit vector across the chord)
// at arc fraction t: a parabola, close to a circle's arc for the turns of a branch.
struct ArcFit {
  Eigen::Vector3d side = Eigen::Vector3d::Zero();
  double sagitta = 0;
};
ArcFit fit_arc(const Axis& a, std::size_t i, std::size_t j);

// The point of a part of an axis (points i to j) that strays the most from the arc that fits
// the part best, and the length of the part that strays more than `tolerance` from it.
struct Stray {
  std::size_t at = 0;
  double length = 0;
};
Stray stray(const Axis& a, std::size_t i, std::size_t j, double tolerance);

// The axes cut at the given point indices (cuts[k] for axis k, increasing, none at either
// end): a piece after the first continues the one before, starts at its end and has its
// order; an axis starting on a piece is on the piece that holds its position.
std::vector<Axis> split_axes(const std::vector<Axis>& axes,
                             const std::vector<std::vector<std::size_t>>& cuts);

// The unit direction of the axis over arc lengths [from, to] (clamped to the axis): the chord
// between the points nearest to them; the axis's chord when that is too short.
Eigen::Vector3d direction(const Axis& a, double from, double to);

// The point of the axis at arc length s (clamped), interpolated between its points.
Eigen::Vector3d point_at(const Axis& a, double s);

}  // namespace lsys::extract
