// What each module means to cpfg's turtle where that differs from the turtle alphabet's
// (turtle_alphabet.hpp), once: the turtle draws by it (runtime/turtle/src/cpfg.cpp), and the
// compiler names the cpfg drawing commands it leaves out (None).
#pragma once

#include <cstdint>
#include <string_view>

namespace lsys::ir {

// Shared: as the turtle alphabet says; None: nothing is drawn.
enum class CpfgAction : std::uint8_t {
  Shared,
  None,
  Draw,
  DrawNoVertex,
  Move,
  MoveNoVertex,
  PolygonStart,
  PolygonEnd,
  ColourUp,
  ColourDown,
  WidthDown,
  WidthUp,
  Elasticity,
  Surface,
  Sphere,
  Disc,
  TurtleDisc,
  RollVertical,
  MoveTo,
  SetHeading,
  SplineStart,
  SplineNext,
  SplineEnd,
  RadiusTangents,
  Tangents,
  Contour,
  Sides,
  SetMovement,
  IncreaseMovement,
  DecreaseMovement,
  Scale,
  ScaleUp,
  ScaleDown,
  SubStart,
  SubEnd,
  // cpfg's bookkeeping of the frame its tropisms start from (@Tf, @Tp), which lsys's turtle
  // does not need: no effect, and none left out.
  Bookkeeping,
};

inline CpfgAction cpfg_action(std::string_view name, std::uint32_t arity) {
  using A = CpfgAction;
  if (name == "?" && arity >= 1) return A::SubStart;
  static constexpr struct {
    std::string_view name;
    CpfgAction action;
  } kTable[] = {
      {"F", A::Draw},
      {"G", A::DrawNoVertex},
      {"f", A::Move},
      {"g", A::MoveNoVertex},
      {"{", A::PolygonStart},
      {"}", A::PolygonEnd},
      {";", A::ColourUp},
      {",", A::ColourDown},
      {"!", A::WidthDown},
      {"#", A::WidthUp},
      {"_", A::Elasticity},
      {"@O", A::Sphere},
      {"@o", A::Disc},
      {"@c", A::TurtleDisc},
      {"@v", A::RollVertical},
      {"@M", A::MoveTo},
      {"@R", A::SetHeading},
      {"@Gs", A::SplineStart},
      {"@Gc", A::SplineNext},
      {"@Ge", A::SplineEnd},
      {"@Gt", A::Tangents},
      {"@Gr", A::RadiusTangents},
      {"@#", A::Contour},
      {"@!", A::Sides},
      {"@Ts", A::SetMovement},
      {"@Ti", A::IncreaseMovement},
      {"@Td", A::DecreaseMovement},
      {"@D", A::Scale},
      {"@Di", A::ScaleUp},
      {"@Dd", A::ScaleDown},
      {"@Tf", A::Bookkeeping},
      {"@Tp", A::Bookkeeping},
      {"$", A::SubEnd},
      {"'", A::None},
      {"~", A::None},
      {"?", A::None},
  };
  for (const auto& e : kTable)
    if (e.name == name) return e.action;
  if (name.size() == 2 && name[0] == '~') return A::Surface;
  if (!name.empty() && name[0] == '@') return A::None;  // textures, labels, rayshade, ...
  return A::Shared;
}

}  // namespace lsys::ir
