// The turtle itself: its state, the stack of '[', and what each module does to them. Shared
// by interpret(), which keeps the geometry it draws, and answer_queries(), which follows only
// its position and frame, so that the two can never disagree on where the turtle stands.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "lsys/ir/program.hpp"
#include "lsys/ir/turtle_alphabet.hpp"
#include "lsys/turtle/geometry.hpp"
#include "lsys/turtle/turtle.hpp"

namespace lsys::turtle::detail {

struct State {
  geom::Vec3 position{0, 0, 0};
  geom::Frame frame;
  double width = 0;
  geom::Color colour;
  std::int64_t colour_index = 0;
  std::int32_t last = geom::kNone;  // the segment that ends where the turtle stands
  bool in_new_branch = false;       // a '[' since `last`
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
  geom::Geometry take() { return std::move(geometry_); }

 private:
  template <typename T>
  void add(std::vector<T>& v, T x);
  void draw(double length);
  void move(double length);
  void vertex();
  void bend();
  void colour(const double* args, std::uint32_t n);
  void leaf(double s);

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
};

}  // namespace lsys::turtle::detail
