// Refining a fine skeleton (root at 0, every parent before its children): pruning spurious
// twigs, placing forks where the branch axes meet, smoothing positions and radii along the
// unbranched chains.
#pragma once

#include <cstddef>
#include <vector>

#include "lsys/extractor/tree.hpp"

namespace lsys::extract {

// Removes tip chains shorter than `min_length` (from their fork, plus the fork's radius);
// repeats while something is removed. Returns the number of chains removed.
std::size_t prune_twigs(std::vector<SkeletonNode>& s, double min_length);

// Moves each fork to the point nearest the axes of its parent and child chains (their lines
// through `span` nodes), at most `max_shift` plus twice the fork's radius away, and drops the
// parent-chain nodes that the fork passes (cross-sections of both arms at once).
void place_forks(std::vector<SkeletonNode>& s, std::size_t span, double max_shift);

// Smooths chain interior positions (binomial 1-2-1, `iterations` times), leaving the root,
// forks and tips in place, takes running medians of the radii along each chain, and makes
// no node thicker than the median of its three nearest ancestors, or, when its radius is at
// least `measured`, than the largest of its ten nearest.
void smooth(std::vector<SkeletonNode>& s, int iterations, double measured);

// A branch's end is cut square by no layer: its last layers hold part of its ring, whose
// sections sit to one side. Where two or more nodes lie within two radii of a tip, they
// move onto the line through the `span` nodes before them (when there are two or more).
void straighten_tips(std::vector<SkeletonNode>& s, std::size_t span);

// The children of every node.
std::vector<std::vector<std::size_t>> child_lists(const std::vector<SkeletonNode>& s);

}  // namespace lsys::extract
