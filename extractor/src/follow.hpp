// The turtle followed module by module with its own frame code (lsys/turtle/frame.hpp), for
// emitters that aim a piece from the frame the turtle will have where the piece starts.
#pragma once

#include <Eigen/Core>

#include "lsys/ir/turtle_alphabet.hpp"
#include "lsys/turtle/frame.hpp"
#include "lsys/turtle/geometry.hpp"

namespace lsys::extract {

struct Turtle {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  geom::Frame frame;

  // What the turtle does after every turtle module.
  void orthonormalize() { turtle::orthonormalize(frame); }
  void act(ir::TurtleAction action, double degrees) {
    turtle::turn(frame, action, degrees);
    orthonormalize();
  }
  void turn(double degrees) { act(ir::TurtleAction::TurnLeft, degrees); }         // +(a)
  void pitch_down(double degrees) { act(ir::TurtleAction::PitchDown, degrees); }  // &(a)
  void roll_right(double degrees) { act(ir::TurtleAction::RollRight, degrees); }  // /(a)
  void forward(double length) {                                                   // F(l)
    position += frame.heading * length;
    orthonormalize();
  }
};

}  // namespace lsys::extract
