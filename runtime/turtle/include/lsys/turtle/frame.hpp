// The turtle's frame code, shared with whoever must follow the turtle exactly (the
// extractor's exact emitter aims each piece from the frame the turtle will have there).
#pragma once

#include "lsys/ir/turtle_alphabet.hpp"
#include "lsys/turtle/geometry.hpp"

namespace lsys::turtle {

// Turns the frame as the module of `action` does with angle `degrees` (turtle.hpp gives the
// formulas): TurnLeft, TurnRight, PitchDown, PitchUp, RollLeft, RollRight; TurnAround and
// RollHorizontal ignore the angle. Any other action leaves the frame as it is.
void turn(geom::Frame& frame, ir::TurtleAction action, double degrees);

// What the turtle does to its frame after every module it interprets: makes it orthonormal
// again, so that rounding does not add up over many rotations.
void orthonormalize(geom::Frame& frame);

}  // namespace lsys::turtle
