// cpfg's turtle: what the modules of a cpfg file mean where cpfg's turtle differs from ours
// (docs/cpfg.md, "Drawing"), with the view file's settings (ir::CpfgView). cpfg's frame is
// ours turned so that its +Y is our +Z: a cpfg point (X, Y, Z) is our (X, -Z, Y), and its up
// vector is our -U (its frame has the other handedness; the rotations come out the same).
#include <algorithm>
#include <cmath>

#include "lsys/ir/cpfg_alphabet.hpp"
#include "lsys/turtle/frame.hpp"
#include "machine.hpp"

namespace lsys::turtle::detail {

namespace {

using geom::Vec3;
using A = ir::CpfgAction;

Vec3 ours(double x, double y, double z) {
  return Vec3(x, -z, y);
}
Vec3 ours(const ir::Point3& p) {
  return ours(p[0], p[1], p[2]);
}

}  // namespace

void Turtle::cpfg_setup() {
  const ir::CpfgView& v = p_.view;
  for (const ir::Symbol& s : p_.symbols) {
    cpfg_actions_.push_back(ir::cpfg_action(s.name, s.arity));
    surface_ids_.push_back(s.name.size() == 2 ? s.name[1] : '\0');
  }
  state_.cpfg.scale = v.scale;
  state_.cpfg.elasticity = v.elasticity;
  state_.cpfg.sides = v.sides;
  for (std::size_t i = 0; i < v.movements.size() && i < kMaxMovements; ++i)
    state_.cpfg.movements[i] = v.movements[i].elasticity;
  state_.width = v.width * v.scale * o_.width_scale;
  state_.colour_index = v.colour;
  state_.colour = cpfg_colour(v.colour);
}

geom::Color Turtle::cpfg_colour(std::int64_t index) const {
  const auto& colours = p_.view.colours;
  if (colours.empty()) return palette(index);
  const auto& c = colours[static_cast<std::size_t>(((index % 256) + 256) % 256)];
  return {c[0], c[1], c[2]};
}

void Turtle::cpfg_module(ir::SymbolId sym, const double* args, std::uint32_t n) {
  const ir::CpfgView& v = p_.view;
  CpfgState& c = state_.cpfg;
  geom::Frame& f = state_.frame;
  const auto arg = [&](double fallback) { return n > 0 ? args[0] : fallback; };
  const ir::CpfgAction action = cpfg_actions_[sym];
  switch (action) {
    case A::Draw:
    case A::DrawNoVertex:
    case A::Move:
    case A::MoveNoVertex: {
      cpfg_tropisms();
      const double length = arg(o_.step) * c.scale;
      const bool draws = action == A::Draw || action == A::DrawNoVertex;
      const Vec3 start = state_.position;
      const geom::Frame frame_start = f;
      state_.position += f.heading * length;
      cpfg_bend();
      if (!polygons_.empty()) {
        if (action == A::Draw || action == A::Move) vertex();
      } else if (!draws) {
        state_.last = geom::kNone;
      } else {
        segment(start, frame_start);
      }
      break;
    }
    case A::PolygonStart:
      if (n == 0 || args[0] == 0) polygons_.push_back({{}, state_.colour});
      break;
    case A::PolygonEnd:
      if ((n == 0 || args[0] == 0) && !polygons_.empty()) {  // cpfg ignores an unmatched '}'
        geom::Polygon done = std::move(polygons_.back());
        polygons_.pop_back();
        done.color = state_.colour;
        if (keeps_ && done.vertices.size() >= 3) add(geometry_.polygons, std::move(done));
      }
      break;
    case A::ColourUp:
    case A::ColourDown: {
      const std::int64_t step = action == A::ColourUp ? v.colour_step : -v.colour_step;
      const std::int64_t index = n > 0 ? static_cast<std::int64_t>(std::clamp(args[0], -1e9, 1e9))
                                       : state_.colour_index + step;
      state_.colour_index = ((index % 256) + 256) % 256;
      state_.colour = cpfg_colour(state_.colour_index);
      break;
    }
    case A::WidthDown:
    case A::WidthUp: {
      const double step = (action == A::WidthUp ? 1 : -1) * v.width_step;
      state_.width = n > 0 ? args[0] * c.scale * o_.width_scale
                           : state_.width + step * c.scale * o_.width_scale;
      state_.width = std::max(state_.width, 1e-7);
      break;
    }
    case A::Elasticity: c.elasticity = n > 0 ? args[0] : c.elasticity + v.elasticity_step; break;
    case A::Surface:
      state_.last = geom::kNone;
      cpfg_surface(surface_ids_[sym], args, n);
      break;
    case A::Sphere:
      if (keeps_)
        add(geometry_.spheres,
            geom::Sphere{state_.position, (n > 0 ? args[0] * c.scale : state_.width) / 2,
                         state_.colour});
      break;
    case A::Disc:
      cpfg_disc(Vec3(state_.position.x(), 0, state_.position.z()), Vec3(0, 1, 0),
                n > 0 ? args[0] * c.scale : state_.width);
      break;
    case A::TurtleDisc:
      cpfg_disc(state_.position, f.up, n > 0 ? args[0] * c.scale : state_.width);
      break;
    case A::RollVertical: turn(f, ir::TurtleAction::RollHorizontal, 0); break;
    case A::MoveTo:
      if (n >= 2) {
        state_.position = ours(args[0], args[1], n >= 3 ? args[2] : 0);
        state_.last = geom::kNone;
      }
      break;
    case A::SetHeading:
      if (n >= 2) {
        Vec3 h = ours(args[0], args[1], n >= 3 ? args[2] : 0);
        h = h.norm() > 0 ? h.normalized() : Vec3(0, 0, 1);
        const Vec3 u = n >= 6 ? Vec3(-ours(args[3], args[4], args[5])) : Vec3::Zero();
        if (u.norm() > 0 && std::abs(u.dot(h)) < 1e-12) {
          f.heading = h;
          f.up = u.normalized();
          f.left = f.up.cross(h);
        } else {
          carry(f, f.heading, h);
        }
      }
      break;
    case A::SplineStart:
      c.spline = {true, state_.position, f, state_.width, c.leave, c.contour, c.radius_tangents};
      break;
    case A::SplineNext:
    case A::SplineEnd: cpfg_spline_point(arg(4), action == A::SplineEnd); break;
    case A::Tangents:
      if (n > 0) {
        c.arrive = args[0];
        c.leave = n >= 2 ? args[1] : args[0];
      }
      break;
    case A::RadiusTangents: {
      const auto polar = [](double degrees, double length) {
        return std::array<double, 2>{std::cos(degrees * M_PI / 180) * length,
                                     std::sin(degrees * M_PI / 180) * length};
      };
      if (n == 1) c.scale_radius_tangents = args[0] != 0;
      if (n >= 2) c.radius_tangents[0] = c.radius_tangents[1] = polar(args[0], args[1]);
      if (n >= 4) c.radius_tangents[1] = polar(args[2], args[3]);
      break;
    }
    case A::Contour:
      c.contour = n > 0 ? static_cast<std::int32_t>(std::clamp(args[0], -1e9, 1e9)) : 0;
      break;
    case A::Sides:
      c.sides = n > 0 ? static_cast<std::uint32_t>(std::clamp(args[0], 3.0, 64.0)) : 8;
      break;
    case A::SetMovement:
    case A::IncreaseMovement:
    case A::DecreaseMovement: {
      const double id = std::floor(arg(0)) - 1;
      if (n == 0 || id < 0 ||
          id >= static_cast<double>(std::min(v.movements.size(), kMaxMovements)))
        break;
      const auto k = static_cast<std::size_t>(id);
      const double by = n >= 2 ? args[1] : v.movements[k].step;
      c.movements[k] = action == A::SetMovement        ? (n >= 2 ? args[1] : 0)
                       : action == A::IncreaseMovement ? c.movements[k] + by
                                                       : c.movements[k] - by;
      break;
    }
    case A::Scale:
      if (n > 0) c.scale = args[0];
      break;
    case A::ScaleUp:
    case A::ScaleDown: {
      const double by = arg(1);
      if (by != 0) c.scale = action == A::ScaleUp ? c.scale * by : c.scale / by;
      break;
    }
    case A::SubStart: {  // '?(n, s)': the sub-L-system's modules drawn s times as large
      sub_scales_.push_back(c.scale);
      const double scale = n >= 2 ? c.scale * args[1] : c.scale;
      if (c.scale != 0) state_.width *= scale / c.scale;
      c.scale = scale;
      break;
    }
    case A::SubEnd:
      if (!sub_scales_.empty()) {  // cpfg ignores an unmatched '$'
        const double scale = sub_scales_.back();
        sub_scales_.pop_back();
        if (c.scale != 0) state_.width *= scale / c.scale;
        c.scale = scale;
      }
      break;
    case A::Shared:
    case A::Bookkeeping:
    case A::None: break;
  }
}

// The view file's tropisms, before every step: the heading turns towards the sum V of their
// directions (at their angle to T) times their elasticities, by |H x V| radians (at most 1).
void Turtle::cpfg_tropisms() {
  const auto& movements = p_.view.movements;
  geom::Frame& f = state_.frame;
  Vec3 toward = Vec3::Zero();
  for (std::size_t i = 0; i < movements.size() && i < kMaxMovements; ++i) {
    const double e = state_.cpfg.movements[i];
    if (e == 0 || movements[i].torque) continue;  // torques: cpfg_torques()
    const Vec3 t = ours(movements[i].direction);
    const double gamma = movements[i].angle * M_PI / 180;
    Vec3 across = f.heading - t * f.heading.dot(t) / std::max(t.squaredNorm(), 1e-300);
    across = across.norm() > 1e-12 ? Vec3(across.normalized() * t.norm()) : Vec3::Zero();
    toward += e * (std::cos(gamma) * t + std::sin(gamma) * across);
  }
  const Vec3 axis = f.heading.cross(toward);
  const double len = axis.norm();
  if (len >= 1e-6) {
    const Eigen::AngleAxisd r(std::min(len, 1.0), axis / len);
    f.heading = r * f.heading;
    f.left = r * f.left;
    f.up = r * f.up;
  }
  cpfg_torques();
}

// The view file's torques, after its tropisms: the turtle rolls about its heading by
// |U' x D| radians (at most 1), where U' is cpfg's up (our -U) and D the sum V of the torques'
// directions times their elasticities, made perpendicular to H (D = (V/|V| - (H.V/|V|) H)|V|);
// as cpfg's code turns it, U' turns away from D.
void Turtle::cpfg_torques() {
  const auto& movements = p_.view.movements;
  geom::Frame& f = state_.frame;
  Vec3 sum = Vec3::Zero();
  for (std::size_t i = 0; i < movements.size() && i < kMaxMovements; ++i)
    if (movements[i].torque) sum += state_.cpfg.movements[i] * ours(movements[i].direction);
  const double length = sum.norm();
  if (length == 0) return;
  const Vec3 v = sum / length;
  const Vec3 across = f.heading.cross(v);
  if (across.squaredNorm() <= 1e-8) return;  // the heading along the torque
  const Vec3 d = across.cross(f.heading) * length;
  const Vec3 axis = (-f.up).cross(d);
  const double len = axis.norm();
  if (len < 1e-7) return;
  const Eigen::AngleAxisd r(-std::min(len, 1.0), axis / len);
  f.left = r * f.left;
  f.up = r * f.up;
}

// `tropism direction:` with the elasticity of '_', after every step: the heading turns by
// asin(e T.U) towards U, then by asin(e T.L) towards L.
void Turtle::cpfg_bend() {
  const double e = state_.cpfg.elasticity;
  if (e == 0) return;
  geom::Frame& f = state_.frame;
  const Vec3 t = ours(p_.view.tropism).normalized();
  const auto tilt = [](Vec3& a, Vec3& b, double s) {
    s = std::clamp(s, -1.0, 1.0);
    const double k = std::sqrt(1 - s * s);
    const Vec3 na = a * k + b * s;
    b = b * k - a * s;
    a = na;
  };
  tilt(f.heading, f.up, e * t.dot(f.up));
  tilt(f.heading, f.left, e * t.dot(f.left));
}

}  // namespace lsys::turtle::detail
