// The skeleton the turtle drew: one node per segment end, plus a root node at the start of
// every segment without a parent. A node's parent is the node at its segment's start: the
// parent segment's end node (for continuations and lateral branches alike, so forks appear
// where branches meet) or the segment's root node. Ids are 0, 1, ... in segment order; a
// node's radius is its segment's (half the '!' width), core::Radii::Segment.
#pragma once

#include "lsys/core/skeleton.hpp"
#include "lsys/turtle/geometry.hpp"

namespace lsys::turtle {

core::Skeleton skeleton_of(const geom::Geometry& g);

}  // namespace lsys::turtle
