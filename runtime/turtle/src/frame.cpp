// The frame rotations of the turtle (turtle.hpp has the conventions).
#include "lsys/turtle/frame.hpp"

#include <cmath>

namespace lsys::turtle {

namespace {

using geom::Vec3;

// Rotates a and b (both perpendicular to the axis) by `degrees` in their plane: a turns
// toward b.
void rotate(Vec3& a, Vec3& b, double degrees) {
  double r = degrees * M_PI / 180.0, c = std::cos(r), s = std::sin(r);
  Vec3 na = a * c + b * s;
  Vec3 nb = b * c - a * s;
  a = na;
  b = nb;
}

// '$': L becomes horizontal, L = (V x H) / |V x H| with V = +Z.
void roll_horizontal(geom::Frame& f) {
  Vec3 l = Vec3(0, 0, 1).cross(f.heading);
  if (l.norm() < 1e-9) return;
  f.left = l.normalized();
  f.up = f.heading.cross(f.left);
}

}  // namespace

void turn(geom::Frame& f, ir::TurtleAction action, double degrees) {
  using A = ir::TurtleAction;
  switch (action) {
    case A::TurnLeft: rotate(f.heading, f.left, degrees); break;
    case A::TurnRight: rotate(f.heading, f.left, -degrees); break;
    case A::PitchDown: rotate(f.heading, f.up, -degrees); break;
    case A::PitchUp: rotate(f.heading, f.up, degrees); break;
    case A::RollLeft: rotate(f.left, f.up, degrees); break;
    case A::RollRight: rotate(f.left, f.up, -degrees); break;
    case A::TurnAround: rotate(f.heading, f.left, 180); break;
    case A::RollHorizontal: roll_horizontal(f); break;
    default: break;
  }
}

void orthonormalize(geom::Frame& f) {
  f.heading.normalize();
  f.up = f.heading.cross(f.left).normalized();
  f.left = f.up.cross(f.heading).normalized();
}

}  // namespace lsys::turtle
