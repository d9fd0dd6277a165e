// The 3D turtle: reads a derived (and interpreted) module string and produces geometry.
//
// Conventions, fixed once (docs/turtle.md): the world is right-handed with Z up. The turtle
// starts at the origin with heading H = +Z, left L = -X and up U = -Y, so H x L = U and U
// points at a viewer who looks from -Y (the "front" view, +X to the right). Then:
//   +(a) turns left:  H' = H cos a + L sin a,  L' = L cos a - H sin a    (around U)
//   -(a) turns right: the same with -a
//   &(a) pitches down: H' = H cos a - U sin a, U' = U cos a + H sin a     (around L)
//   ^(a) pitches up:  the same with -a
//   \(a) rolls left:  L' = L cos a + U sin a,  U' = U cos a - L sin a     (around H)
//   /(a) rolls right: the same with -a
// so seen from the front, '+' turns counter-clockwise, as in the figures of ABOP.
#pragma once

#include "lsys/core/error.hpp"

#include <cstdint>
#include <optional>
#include <stdexcept>

#include "lsys/derive/derive.hpp"
#include "lsys/ir/program.hpp"
#include "lsys/turtle/geometry.hpp"

namespace lsys::turtle {

struct Options {
  double step = 1;                    // length of F, f, G, g written without a parameter
  std::optional<double> angle;        // angle of + - & ^ \ / without one (default: the file's)
  double width = 0.1;                 // initial branch diameter
  double width_scale = 1;             // multiplies every width ('!' and the initial one)
  std::uint64_t max_elements = 0;     // an error past this many elements; 0: default_max_elements
  std::uint32_t derivation_step = 0;  // the step the string is from, told in errors
};

// A module whose parameter is not finite or that takes the turtle to a point or width that is
// not finite (named with its position and the step), or a limit passed. A user error.
struct TurtleError : core::InputError {
  using core::InputError::InputError;
};

// The colour of ';(i)': the default palette (bark browns, leaf greens, flower colours),
// indexed modulo its size.
geom::Color palette(std::int64_t index);

// What fits in about half of this machine's memory.
std::uint64_t default_max_elements();

geom::Geometry interpret(const ir::Program& program, const derive::String& string,
                         const Options& options = {});

}  // namespace lsys::turtle
