// What a cpfg object's view file (.v) and its companions (.map or .mat colours, .s surfaces,
// .con contours) tell the turtle, in cpfg's own frame (the turtle starts heading +Y with left
// -X and up -Z; runtime/turtle/src/cpfg.cpp turns it into ours). docs/cpfg.md lists the
// keywords read.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

namespace lsys::ir {

using Point3 = std::array<double, 3>;

// `tropism:` (or `torque:`) of the view file: direction T, angle to it in degrees (0 bends
// towards T, 90 across it), elasticity and its step for @Ti/@Td.
struct CpfgMovement {
  Point3 direction{0, 1, 0};
  double angle = 0, elasticity = 0, step = 0;
  bool torque = false;
};

// `surface: X FILE SIZE [S T]`: a .s file's Bezier patches (16 control points each, rows of
// four), already moved by the contact point, turned into the turtle's frame (x along L, y
// along H, z along U) and scaled to SIZE; `end` is where the turtle goes after drawing it.
struct CpfgSurface {
  char id = 0;
  std::vector<std::array<Point3, 16>> patches;
  Point3 end{0, 0, 0};
  std::uint32_t s = 5, t = 5;  // subdivisions of each patch
};

// `contour: N FILE`: the control points (multiplicities expanded) of a uniform cubic
// B-spline in the x-y plane, for the cross-section of generalized cylinders (@#(N)).
struct CpfgContour {
  std::int32_t id = 0;
  std::vector<Point3> points;
  bool closed = false;
};

enum class CpfgLineStyle : std::uint8_t { Pixel, Polygon, Cylinder };

struct CpfgView {
  double angle = 45;                           // `angle increment:` or 360 / `angle factor:`
  std::int32_t colour = 128, colour_step = 1;  // `initial color:`, `color increment:`
  double width = 1, width_step = 0;            // `initial line width:`, `line width increment:`
  CpfgLineStyle line_style = CpfgLineStyle::Pixel;
  // `twist of cylinders: on`: a generalized cylinder's cross-section turns with the turtle's
  // roll from one of its points to the next (off: carried along the axis without turning).
  bool twist_cylinders = false;
  double scale = 1;  // `initial scale:`
  // The old tropism: `tropism direction:`, `initial elasticity:`, `elasticity increment:`.
  Point3 tropism{0, 1, 0};
  double elasticity = 0, elasticity_step = 0;
  std::vector<CpfgMovement> movements;
  std::vector<CpfgSurface> surfaces;
  std::vector<CpfgContour> contours;
  std::uint32_t sides = 8;  // `contour sides:`: points around a generalized cylinder
  // The colours by index (from the .map file, or the diffuse colours of the .mat file), 0-1,
  // and the background (the map's entry 0, or material 0's emission); empty when the object
  // names neither.
  std::vector<std::array<float, 3>> colours;
  std::array<float, 3> background{0, 0, 0};
  Point3 viewpoint{0, 0, 1}, target{0, 0, 0};  // `viewpoint:`, `view reference point:`
  double twist = 0;  // `twist:` (tenths of a degree), in degrees: the camera's up turned
                     // counter-clockwise on the screen
  bool has_view_file = false;
  // The animate file's frames, the derivation steps `render --steps` draws; empty without one.
  std::vector<std::uint32_t> frames;
};

}  // namespace lsys::ir
