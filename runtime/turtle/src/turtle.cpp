// The turtle interpretation of a module string (LANGUAGE.md "Turtle interpretation").
#include "lsys/turtle/turtle.hpp"

#include <cmath>
#include <vector>

#include <fmt/format.h>
#include <Eigen/Geometry>

#include "lsys/core/limits.hpp"
#include "lsys/ir/turtle_alphabet.hpp"
#include "lsys/turtle/frame.hpp"
#include "machine.hpp"

namespace lsys::turtle {

namespace detail {

using geom::Vec3;

using A = ir::TurtleAction;

Turtle::Turtle(const ir::Program& p, const Options& o, Drawing drawing)
    : p_(p),
      o_(o),
      keeps_(drawing == Drawing::Kept),
      angle_(o.angle.value_or(p.angle)),
      max_elements_(o.max_elements ? o.max_elements : default_max_elements()) {
  alphabet_.reserve(p.symbols.size());
  for (const ir::Symbol& s : p.symbols) alphabet_.push_back(ir::find_turtle_symbol(s.name));
  state_.width = o.width * o.width_scale;
  state_.colour = palette(0);
  if (p.has_tropism) tropism_ = Vec3(p.tropism[0], p.tropism[1], p.tropism[2]);
  if (p.cpfg) cpfg_setup();
}

void Turtle::module(ir::SymbolId sym, const double* args, std::size_t position) {
  const ir::TurtleSymbol* symbol = alphabet_[sym];
  // Not a turtle module; '%', which the rewriter acts on and the turtle passes over; or a
  // query, whose parameters are the turtle's answer, not an order to it.
  // A cpfg file's module may mean something else to cpfg's turtle (cpfg.cpp).
  const bool cpfg_own = p_.cpfg && cpfg_actions_[sym] != ir::CpfgAction::Shared;
  if (!cpfg_own && (symbol == nullptr || symbol->action == A::Cut || ir::is_query(symbol->action)))
    return;
  const std::uint32_t n = p_.symbols[sym].arity;
  for (std::uint32_t k = 0; k < n; ++k)
    if (!std::isfinite(args[k]))
      throw TurtleError(fmt::format(
          "module {} at position {} of the string after step {} has a parameter that is not "
          "a finite number ({})",
          p_.symbols[sym].name, position, o_.derivation_step, args[k]));
  auto arg = [&](double fallback) { return n > 0 ? args[0] : fallback; };
  geom::Frame& f = state_.frame;
  if (cpfg_own) cpfg_module(sym, args, n);
  if (!cpfg_own) switch (symbol->action) {
      case A::Draw: draw(arg(o_.step)); break;
      case A::Move: move(arg(o_.step)); break;
      case A::TurnLeft:
      case A::TurnRight:
      case A::PitchDown:
      case A::PitchUp:
      case A::RollLeft:
      case A::RollRight:
      case A::TurnAround:
      case A::RollHorizontal: turn(f, symbol->action, arg(angle_)); break;
      case A::Push:
        stack_.push_back(state_);
        state_.in_new_branch = true;
        break;
      case A::Pop:
        if (stack_.empty() && p_.cpfg) break;  // cpfg ignores an unmatched ']'
        if (stack_.empty())
          throw TurtleError(fmt::format("']' at position {} closes no '['", position));
        state_ = stack_.back();
        stack_.pop_back();
        break;
      case A::Width: state_.width = n > 0 ? args[0] * o_.width_scale : state_.width * 0.7; break;
      case A::Colour: colour(args, n); break;
      case A::NextColour: state_.colour = palette(++state_.colour_index); break;
      case A::PolygonStart:
        polygons_.push_back({{}, state_.colour});
        vertex();
        break;
      case A::PolygonVertex: vertex(); break;
      case A::PolygonEnd:
        if (polygons_.empty())
          throw TurtleError(fmt::format("'}}' at position {} closes no '{{'", position));
        if (polygons_.back().vertices.size() >= 3) add(geometry_.polygons, polygons_.back());
        polygons_.pop_back();
        break;
      case A::Leaf:
        if (keeps_) leaf(arg(1));
        break;
      case A::Sphere:
        if (keeps_)
          add(geometry_.spheres,
              geom::Sphere{state_.position, arg(state_.width) / 2, state_.colour});
        break;
      case A::Cut:
      case A::QueryPosition:
      case A::QueryHeading:
      case A::QueryLeft:
      case A::QueryUp: break;
    }
  if (!state_.position.allFinite() || !std::isfinite(state_.width))
    throw TurtleError(fmt::format(
        "module {} at position {} of the string after step {} takes the turtle to a {} that "
        "is not finite",
        p_.symbols[sym].name, position, o_.derivation_step,
        state_.position.allFinite() ? "width" : "point"));
  orthonormalize(f);
}

template <typename T>
void Turtle::add(std::vector<T>& v, T x) {
  if (++elements_ > max_elements_)
    throw TurtleError(
        fmt::format("the geometry would have more than {} elements, the limit", max_elements_));
  v.push_back(std::move(x));
}

void Turtle::draw(double length) {
  if (!polygons_.empty()) {  // inside '{ }' a step only records a vertex
    move(length);
    return;
  }
  const Vec3 start = state_.position;
  const geom::Frame frame_start = state_.frame;
  state_.position += state_.frame.heading * length;
  bend();
  segment(start, frame_start);
}

void Turtle::segment(const Vec3& start, const geom::Frame& frame_start) {
  if (!keeps_) return;
  add(geometry_.segments, geom::Segment{start, state_.position, frame_start, state_.frame,
                                        state_.width / 2, state_.colour, state_.last,
                                        state_.in_new_branch && state_.last != geom::kNone});
  state_.last = static_cast<std::int32_t>(geometry_.segments.size() - 1);
  state_.in_new_branch = false;
}

void Turtle::move(double length) {
  state_.position += state_.frame.heading * length;
  state_.last = geom::kNone;
  if (!polygons_.empty()) vertex();
}

void Turtle::vertex() {
  if (polygons_.empty() || !keeps_) return;
  std::vector<Vec3>& v = polygons_.back().vertices;
  if (v.empty() || (v.back() - state_.position).norm() > 1e-12) v.push_back(state_.position);
}

// Tropism (ABOP eq. 2.7): the heading turns toward T by e |H x T| radians.
void Turtle::bend() {
  if (!tropism_) return;
  Vec3 axis = state_.frame.heading.cross(*tropism_);
  double norm = axis.norm();
  if (norm < 1e-12) return;
  Eigen::AngleAxisd r(p_.tropism_strength * norm, axis / norm);
  state_.frame.heading = r * state_.frame.heading;
  state_.frame.left = r * state_.frame.left;
  state_.frame.up = r * state_.frame.up;
}

void Turtle::colour(const double* args, std::uint32_t n) {
  if (n >= 3) {
    double scale = (args[0] > 1 || args[1] > 1 || args[2] > 1) ? 255.0 : 1.0;
    state_.colour = {static_cast<float>(args[0] / scale), static_cast<float>(args[1] / scale),
                     static_cast<float>(args[2] / scale)};
    return;
  }
  state_.colour_index =
      n > 0 ? static_cast<std::int64_t>(std::floor(args[0])) : state_.colour_index + 1;
  state_.colour = palette(state_.colour_index);
}

// '~(s)': the predefined leaf, a pointed oval of length s in the H-L plane, green.
void Turtle::leaf(double s) {
  const geom::Frame& f = state_.frame;
  geom::Polygon p;
  p.color = palette(2);
  const int n = 8;
  for (int i = 0; i <= n; ++i) {  // one edge, base to tip
    double t = static_cast<double>(i) / n;
    p.vertices.push_back(state_.position + f.heading * (s * t) +
                         f.left * (0.3 * s * std::sin(M_PI * t)));
  }
  for (int i = n - 1; i > 0; --i) {  // and back along the other
    double t = static_cast<double>(i) / n;
    p.vertices.push_back(state_.position + f.heading * (s * t) -
                         f.left * (0.3 * s * std::sin(M_PI * t)));
  }
  add(geometry_.polygons, p);
}

}  // namespace detail

geom::Color palette(std::int64_t index) {
  static constexpr geom::Color kPalette[] = {
      {0.45f, 0.30f, 0.18f},  // 0 bark
      {0.33f, 0.22f, 0.13f},  // 1 dark bark
      {0.30f, 0.58f, 0.20f},  // 2 leaf
      {0.45f, 0.70f, 0.25f},  // 3 light leaf
      {0.20f, 0.42f, 0.15f},  // 4 dark leaf
      {0.85f, 0.20f, 0.25f},  // 5 red flower
      {0.95f, 0.80f, 0.20f},  // 6 yellow flower
      {0.95f, 0.95f, 0.92f},  // 7 white flower
      {0.55f, 0.35f, 0.70f},  // 8 violet
      {0.60f, 0.55f, 0.45f},  // 9 grey wood
  };
  constexpr std::int64_t n = sizeof kPalette / sizeof kPalette[0];
  return kPalette[((index % n) + n) % n];
}

std::uint64_t default_max_elements() {
  // Half the memory for elements as large as a segment.
  return core::items_in_memory(2, sizeof(geom::Segment));
}

geom::Geometry interpret(const ir::Program& program, const derive::String& string,
                         const Options& options) {
  detail::Turtle t(program, options, detail::Drawing::Kept);
  std::size_t position = 0;
  string.for_each(program,
                  [&](ir::SymbolId sym, const double* args) { t.module(sym, args, position++); });
  return t.take();
}

}  // namespace lsys::turtle
