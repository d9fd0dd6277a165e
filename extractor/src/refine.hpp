// Refining a fine skeleton (root at 0, every parent before its children): pruning spurious
// twigs, placing forks where the branch axes meet, smoothing positions and radii along the
// unbranched chains.
#pragma once

#include <cstddef>
#include <cstdint>
#include <numbers>
#include <vector>

#include <Eigen/Core>

#include "lsys/extractor/tree.hpp"

namespace lsys::extract {

// Removes tip chains shorter than `min_length` (from their fork, plus the fork's radius);
// repeats while something is removed. Returns the number of chains removed.
// `carried`, when given, is one value a node, kept in step with the nodes that stay.
std::size_t prune_twigs(std::vector<core::SkeletonNode>& s, double min_length,
                        std::vector<double>* carried = nullptr);

// Moves each fork to the point nearest the axes of its parent and child chains (their lines
// through `span` nodes), at most `max_shift` plus twice the fork's radius away, and drops the
// parent-chain nodes that the fork passes (cross-sections of both arms at once).
void place_forks(std::vector<core::SkeletonNode>& s, std::size_t span, double max_shift);

// Smooths chain interior positions (binomial 1-2-1, `iterations` times), leaving the root,
// forks and tips in place, takes running medians of the radii along each chain, and makes
// no node thicker than the median of its three nearest ancestors, or, when its radius is at
// least `measured`, than the largest of its ten nearest.
void smooth(std::vector<core::SkeletonNode>& s, int iterations, double measured);

// A branch's end is cut square by no layer: its last layers hold part of its ring, whose
// sections sit to one side. Where two or more nodes lie within two radii of a tip, they
// move onto the line through the `span` nodes before them (when there are two or more).
void straighten_tips(std::vector<core::SkeletonNode>& s, std::size_t span);

// Refits each node to the points of the straight stretch of branch around it: `window`
// long, through forks along the child that turns least, ending where a chain turns more than
// `turn`. Each point of `cloud` listed in `points` belongs to the nearest edge whose axis it
// lies near: within three radii of a thin one (thinner than `measured`; at least 1.5
// spacings), within 1.5 radii plus 2 spacings of a thick one. One cylinder is fitted
// through the stretch's points (robust: soft-L1 weights at half a spacing).
// - A thin node (a twig's cross-section near the scan's resolution holds a handful of
//   points, too few to fit) with `min_points` points takes the cylinder's radius less the
//   points' robust scatter s, sqrt(r^2 - s^2) (range noise widens a thin fit), when that is
//   0.4 to 2.5 times its radius.
// - A thick node (its section may hold part of its ring, off the axis) with twice as many
//   points moves onto the cylinder's axis, when the cylinder's radius is within a factor 2
//   of the node's and the move is at most the node's radius.
// A tip (its section the barycenter of its branch's last layer, short of the end) moves out
// along its edge to the 95th percentile of its points beyond it, when 3 or more are.
// The radii then take running medians along the chains again, each no thicker than the
// largest of its ten nearest ancestors. Returns the scan's noise: the median over the thick
// nodes of their points' robust scatter about their cylinders (0 when no thick node fitted).
struct StretchFit {
  double measured = 0, spacing = 0, window = 0;
  double turn = 25 * std::numbers::pi / 180;  // radians
  std::size_t min_points = 10;
};
double refit_stretches(std::vector<core::SkeletonNode>& s,
                       const std::vector<Eigen::Vector3f>& cloud,
                       const std::vector<std::uint32_t>& points, const StretchFit& o,
                       unsigned threads);

// The children of every node.
std::vector<std::vector<std::size_t>> child_lists(const std::vector<core::SkeletonNode>& s);

}  // namespace lsys::extract
