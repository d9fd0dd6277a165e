// The turtle: frames on hand-computed cases, one segment per drawing module, parents of
// segments, tropism, bounding boxes, and which way the ABOP plants lean.
#include <cmath>

#include "lsys/grow/grow.hpp"
#include "lsys/turtle/frame.hpp"
#include "lsys/turtle/turtle.hpp"
#include "support.hpp"

namespace {

using lsys::geom::Vec3;

lsys::geom::Geometry turtle(const std::string& source, int steps = -1) {
  lsys::ir::Program p = lsys::test::compile_ok(source);
  lsys::grow::Options o;
  o.derive.steps = steps < 0 ? p.derivation_length : static_cast<std::uint32_t>(steps);
  return lsys::grow::grow(p, o).geometry;
}

bool near(const Vec3& a, const Vec3& b) {
  return (a - b).norm() < 1e-9;
}

Vec3 end_of(const std::string& axiom) {
  return turtle("axiom: " + axiom + "\n").segments.back().end;
}

}  // namespace

TEST_CASE("turtle: the initial frame heads up, L = -X, U = -Y, right-handed") {
  lsys::geom::Frame f;
  CHECK(near(f.heading, Vec3(0, 0, 1)));
  CHECK(near(f.left, Vec3(-1, 0, 0)));
  CHECK(near(f.up, Vec3(0, -1, 0)));
  CHECK(near(f.heading.cross(f.left), f.up));
  CHECK(near(end_of("F"), Vec3(0, 0, 1)));
  CHECK(near(end_of("F(2.5)"), Vec3(0, 0, 2.5)));
}

TEST_CASE("turtle: each rotation on hand-computed cases") {
  // + turns toward L (-X): counter-clockwise seen from the front (-Y).
  CHECK(near(end_of("+(90) F"), Vec3(-1, 0, 0)));
  CHECK(near(end_of("-(90) F"), Vec3(1, 0, 0)));
  // & pitches toward -U (+Y, away from the viewer), ^ toward U.
  CHECK(near(end_of("&(90) F"), Vec3(0, 1, 0)));
  CHECK(near(end_of("^(90) F"), Vec3(0, -1, 0)));
  // \ rolls L toward U: afterwards a left turn heads along the old U (-Y).
  CHECK(near(end_of("\\(90) +(90) F"), Vec3(0, -1, 0)));
  CHECK(near(end_of("/(90) +(90) F"), Vec3(0, 1, 0)));
  CHECK(near(end_of("|F"), Vec3(0, 0, -1)));
  // 30 degrees: the heading's components are the cosine and sine.
  CHECK(near(end_of("+(30) F"), Vec3(-0.5, 0, std::sqrt(3) / 2)));
  // The default angle comes from 'angle:'.
  CHECK(near(turtle("angle: 90\naxiom: +F\n").segments[0].end, Vec3(-1, 0, 0)));
}

TEST_CASE("turtle: its frame code (frame.hpp) is exactly what interpret does") {
  // The exact emitter follows the turtle with these functions, so they must agree to the bit.
  using A = lsys::ir::TurtleAction;
  lsys::geom::Geometry g = turtle("axiom: +(30) &(20) \\(10) -(5) ^(7) /(3) | $ F\n");
  lsys::geom::Frame f;
  const std::pair<A, double> moves[] = {
      {A::TurnLeft, 30}, {A::PitchDown, 20}, {A::RollLeft, 10},  {A::TurnRight, 5},
      {A::PitchUp, 7},   {A::RollRight, 3},  {A::TurnAround, 0}, {A::RollHorizontal, 0}};
  for (const auto& [action, degrees] : moves) {
    lsys::turtle::turn(f, action, degrees);
    lsys::turtle::orthonormalize(f);
  }
  CHECK(g.segments.at(0).frame_start.heading == f.heading);
  CHECK(g.segments.at(0).frame_start.left == f.left);
  CHECK(g.segments.at(0).frame_start.up == f.up);
}

TEST_CASE("turtle: $ rolls so that L is horizontal") {
  lsys::geom::Geometry g = turtle("axiom: &(60) \\(35) $ F\n");
  const lsys::geom::Frame& f = g.segments[0].frame_start;
  CHECK(std::abs(f.left.z()) < 1e-9);
  CHECK(std::abs(f.left.norm() - 1) < 1e-9);
  CHECK(near(f.heading.cross(f.left), f.up));
  // L = V x H / |V x H| with V = +Z: heading (0, sin 60, cos 60) gives L = (-1, 0, 0).
  CHECK(near(f.left, Vec3(-1, 0, 0)));
}

TEST_CASE("turtle: [ and ] restore position and frame; one segment per F and G") {
  lsys::geom::Geometry g = turtle("axiom: F [ +F G ] f F g G\n");
  REQUIRE(g.segments.size() == 5);
  CHECK(near(g.segments[3].start, Vec3(0, 0, 2)));  // after f from (0,0,1)
  CHECK(near(g.segments[4].start, Vec3(0, 0, 4)));
}

TEST_CASE("turtle: segments know the segment they continue and whether they branch") {
  lsys::geom::Geometry g = turtle("axiom: F [ +F ] F f F\n");
  REQUIRE(g.segments.size() == 4);
  CHECK(g.segments[0].parent == lsys::geom::kNone);
  CHECK(g.segments[1].parent == 0);
  CHECK(g.segments[1].lateral);
  CHECK(g.segments[2].parent == 0);
  CHECK_FALSE(g.segments[2].lateral);
  CHECK(g.segments[3].parent == lsys::geom::kNone);  // after a move
}

TEST_CASE("turtle: width, colour, polygons, leaves and spheres") {
  lsys::geom::Geometry g =
      turtle("axiom: !(0.4) F ;(2) F ;(1, 0, 0) F { . +(90) f . +(90) f . } ~(2) @O(3)\n");
  REQUIRE(g.segments.size() == 3);
  CHECK(g.segments[0].radius == doctest::Approx(0.2));
  CHECK(g.segments[1].color == lsys::turtle::palette(2));
  CHECK(g.segments[2].color == lsys::geom::Color{1, 0, 0});
  REQUIRE(g.polygons.size() == 2);
  CHECK(g.polygons[0].vertices.size() == 3);
  CHECK(g.polygons[1].color == lsys::turtle::palette(2));
  REQUIRE(g.spheres.size() == 1);
  CHECK(g.spheres[0].radius == doctest::Approx(1.5));
}

TEST_CASE("turtle: tropism bends the heading toward T by e |H x T| (ABOP eq. 2.7)") {
  lsys::geom::Geometry g = turtle("tropism: 0 0 -1, 0.5\naxiom: -(90) F F\n");
  REQUIRE(g.segments.size() == 2);
  // Heading +X, T = -Z: H x T = (0, 1, 0), so H turns 0.5 rad around +Y, toward -Z.
  Vec3 expected(std::cos(0.5), 0, -std::sin(0.5));
  CHECK(near(g.segments[0].frame_end.heading, expected));
  CHECK(near(g.segments[1].end - g.segments[1].start, expected));
}

TEST_CASE("turtle: a parameter that is not finite is an error naming the module and step") {
  // The derivation refuses to compute one; an environment may still write one.
  lsys::ir::Program p = lsys::test::compile_ok("axiom: A(1)\nA(x) --> F(x)\n");
  lsys::derive::Options o;
  o.steps = 1;
  o.environment = [](lsys::derive::String& s, std::uint32_t steps) {
    if (steps == 1) s.as<std::uint8_t>()->params.data()[0] = std::nan("");
  };
  lsys::derive::Result r = lsys::derive::derive(p, o);
  lsys::turtle::Options t;
  t.derivation_step = 1;
  CHECK_THROWS_WITH_AS(lsys::turtle::interpret(p, r.string, t),
                       doctest::Contains("module F at position 0 of the string after step 1"),
                       lsys::turtle::TurtleError);
}

TEST_CASE("turtle: finite parameters that take it to infinity are an error, not geometry") {
  // Each F(1e308) is finite; the second one takes the turtle past the largest double.
  lsys::ir::Program p = lsys::test::compile_ok("axiom: F(1e308) F(1e308) F\n");
  CHECK_THROWS_WITH_AS(lsys::turtle::interpret(p, lsys::derive::derive(p, {}).string),
                       doctest::Contains("module F at position 1 of the string after step 0 "
                                         "takes the turtle to a point that is not finite"),
                       lsys::turtle::TurtleError);
  lsys::ir::Program w = lsys::test::compile_ok("axiom: !(1e308) F\n");
  lsys::turtle::Options o;
  o.width_scale = 10;
  CHECK_THROWS_WITH_AS(lsys::turtle::interpret(w, lsys::derive::derive(w, {}).string, o),
                       doctest::Contains("module ! at position 0 of the string after step 0 "
                                         "takes the turtle to a width that is not finite"),
                       lsys::turtle::TurtleError);
}

TEST_CASE("turtle: bounding boxes of known figures") {
  // A unit square drawn counter-clockwise from the origin: x in [-1, 0], z in [0, 1].
  lsys::geom::Geometry sq = turtle("angle: 90\naxiom: !(0) F+F+F+F\n");
  lsys::geom::Box b = lsys::geom::bounds(sq);
  CHECK(near(b.min, Vec3(-1, 0, 0)));
  CHECK(near(b.max, Vec3(0, 0, 1)));
  // Koch snowflake F++F++F at n=0, angle 60: an equilateral triangle of side 1.
  lsys::geom::Box k = lsys::geom::bounds(turtle("angle: 60\naxiom: !(0) F++F++F\n"));
  CHECK(k.size().x() == doctest::Approx(std::sqrt(3) / 2));
  CHECK(k.size().z() == doctest::Approx(1));
}

TEST_CASE("turtle: the ABOP Fig. 1.24 plants lean as printed") {
  // Seen from the front, with '+' counter-clockwise as in the book's figures: 1.24c
  // (F -> FF-[-F+F+F]+[+F-F-F]) spreads to the right of its stem, 1.24f
  // (X -> F-[[X]+X]+F[+FX]-X) arches its big frond over to the left. A mirrored turtle
  // would swap both.
  auto box = [](const char* file) {
    lsys::Compilation c = lsys::compile_file(std::string(LSYS_SOURCE_DIR) + "/examples/" + file);
    REQUIRE(c.program);
    lsys::derive::Options o;
    o.steps = c.program->derivation_length;
    return lsys::geom::bounds(
        lsys::turtle::interpret(*c.program, lsys::derive::derive(*c.program, o).string));
  };
  lsys::geom::Box c = box("fig1-24c.lsys");
  CHECK(c.max.x() > 2 * -c.min.x());
  lsys::geom::Box f = box("fig1-24f.lsys");
  CHECK(-f.min.x() > 1.5 * f.max.x());
}
