// The turtle itself: its state, the stack of '[', and what each module does to them. Shared
// by interpret(), which keeps the geometry it draws, and answer_queries(), which follows only
// its position and frame, so that the two can never disagree on where the turtle stands.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "lsys/ir/cpfg_alphabet.hpp"
#include "lsys/ir/program.hpp"
#include "lsys/ir/turtle_alphabet.hpp"
#include "lsys/turtle/geometry.hpp"
#include "lsys/turtle/turtle.hpp"

namespace lsys::turtle::detail {

// A cpfg generalized cylinder's last control point (@Gs, @Gc, @Ge).
struct SplinePoint {
  bool open = false;
  geom::Vec3 position{0, 0, 0};
  geom::Frame frame;
  double width = 0, leave = 1.2;
  std::int32_t contour = 0;
  // @Gr: the (t, radius) tangents arriving at this point and leaving it, (0, 0) for linear.
  std::array<std::array<double, 2>, 2> radius_tangents{};
  std::int32_t tube = geom::kNone;  // the last segment of a round cylinder that ends here
};

inline constexpr std::size_t kMaxMovements = 10;

// What cpfg's turtle keeps besides ours: scale (@D), old-style elasticity ('_'), the
// elasticities of the view file's tropisms (@Ts, @Ti, @Td), the generalized cylinder's
// tangent factors (@Gt), contour (@#) and sides (@!), and its open spline.
struct CpfgState {
  double scale = 1, elasticity = 0;
  std::array<double, kMaxMovements> movements{};
  double arrive = 1.2, leave = 1.2;
  std::array<std::array<double, 2>, 2> radius_tangents{};
  bool scale_radius_tangents = false;
  std::int32_t contour = 0;
  std::uint32_t sides = 8;
  SplinePoint spline;
};

// Turns the frame by the least rotation that takes `from` onto `to` (both unit).
inline void carry(geom::Frame& f, const geom::Vec3& from, const geom::Vec3& to) {
  const Eigen::Quaterniond q = Eigen::Quaterniond::FromTwoVectors(from, to);
  f.heading = q * f.heading;
  f.left = q * f.left;
  f.up = q * f.up;
}

struct State {
  geom::Vec3 position{0, 0, 0};
  geom::Frame frame;
  double width = 0;
  geom::Color colour;
  std::int64_t colour_index = 0;
  std::int32_t last = geom::kNone;  // the segment that ends where the turtle stands
  bool in_new_branch = false;       // a '[' since `last`
  CpfgState cpfg;
};

// Whether the turtle keeps what it draws (segments, polygons, leaves, spheres) or only moves
// and turns, allocating nothing per module.
enum class Drawing : std::uint8_t { Kept, Skipped };

class Turtle {
 public:
  Turtle(const ir::Program& p, const Options& o, Drawing drawing);

  // Module `position` of the string, symbol `sym` with its parameters at `args`. Query
  // modules are passed over: answer_queries() answers them, nothing reads them.
  void module(ir::SymbolId sym, const double* args, std::size_t position);

  const geom::Vec3& position() const { return state_.position; }
  const geom::Frame& frame() const { return state_.frame; }
  geom::Geometry take() {
    if (p_.cpfg) cpfg_finish();
    return std::move(geometry_);
  }

 private:
  template <typename T>
  void add(std::vector<T>& v, T x);
  void draw(double length);
  // A segment from `start` (the frame there) to where the turtle stands, continuing `last`.
  void segment(const geom::Vec3& start, const geom::Frame& frame_start);
  void move(double length);
  void vertex();
  void bend();
  void colour(const double* args, std::uint32_t n);
  void leaf(double s);
  // cpfg's turtle (cpfg.cpp): its module, colours, tropisms, surfaces and cylinders.
  void cpfg_setup();
  void cpfg_module(ir::SymbolId sym, const double* args, std::uint32_t n);
  geom::Color cpfg_colour(std::int64_t index) const;
  void cpfg_tropisms();
  void cpfg_torques();
  void cpfg_bend();
  void add_polygon(geom::Polygon p);
  void quad(const geom::Vec3& a, const geom::Vec3& b, const geom::Vec3& c, const geom::Vec3& d);
  void cpfg_surface(char id, const double* args, std::uint32_t n);
  void cpfg_disc(const geom::Vec3& centre, const geom::Vec3& normal, double diameter);
  void cpfg_spline_point(double rings, bool last);
  const std::vector<geom::Vec3>& cpfg_contour(std::int32_t id, std::uint32_t sides);
  void cpfg_finish();

  const ir::Program& p_;
  const Options& o_;
  const bool keeps_;
  double angle_;
  std::vector<const ir::TurtleSymbol*> alphabet_;  // per symbol; null: not the turtle's
  std::optional<geom::Vec3> tropism_;
  State state_;
  std::vector<State> stack_;
  std::vector<geom::Polygon> polygons_;  // open polygons, innermost last
  geom::Geometry geometry_;
  std::uint64_t max_elements_;
  std::uint64_t elements_ = 0;
  std::vector<ir::CpfgAction> cpfg_actions_;  // per symbol, for a cpfg program
  std::vector<char> surface_ids_;             // per symbol: the X of ~X
  // The scales to go back to at each '$' (cpfg's sub-L-systems), innermost last; brackets
  // neither save nor restore them.
  std::vector<double> sub_scales_;
  std::map<std::pair<std::int32_t, std::uint32_t>, std::vector<geom::Vec3>> contours_;
};

}  // namespace lsys::turtle::detail
