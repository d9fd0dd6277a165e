// cpfg's turtle and the view file's settings: each expected value is worked out by hand from
// cpfg's rules (docs/cpfg.md, "Drawing"); cpfg's frame (X, Y, Z) is our (X, -Z, Y).
#include <cmath>
#include <filesystem>
#include <string>

#include "cpfg_support.hpp"
#include "lsys/grow/grow.hpp"

namespace {

namespace fs = std::filesystem;

// The geometry of plant.l in `dir` after its derivation length, read as cpfg's window reads it.
lsys::geom::Geometry draw(const fs::path& dir) {
  lsys::CompileOptions options;
  options.cpfg_window = true;
  lsys::Compilation c = lsys::compile_file((dir / "plant.l").string(), options);
  INFO(lsys::test::diagnostics_text(c));
  REQUIRE(c.program.has_value());
  lsys::grow::Options o;
  o.derive.steps = c.program->derivation_length;
  return lsys::grow::grow(*c.program, o).geometry;
}

void object(const fs::path& dir, const std::string& view, const std::string& axiom) {
  lsys::test::write_file(dir / "plant.v", view);
  lsys::test::write_file(dir / "plant.l", "Lsystem: 1\nAxiom: " + axiom + "\nendlsystem\n");
}

}  // namespace

TEST_CASE("cpfg's view file sets the angle, the width and the step of '#' and '!'") {
  const fs::path dir = lsys::test::fresh_dir("cpfg-widths");
  // No unit after the width: widths are lengths (cpfg's polygon style).
  object(dir, "angle factor: 8\ninitial line width: 2\nline width increment: 0.5\n",
         "F # + F ! ! F");
  const lsys::geom::Geometry g = draw(dir);
  REQUIRE(g.segments.size() == 3);
  CHECK(g.segments[0].radius == doctest::Approx(1));
  CHECK(g.segments[1].radius == doctest::Approx(1.25));
  CHECK(g.segments[2].radius == doctest::Approx(0.75));
  // Up cpfg's +Y (our +Z), then 360/8 = 45 degrees towards its left, -X.
  CHECK((g.segments[0].end - lsys::geom::Vec3(0, 0, 1)).norm() < 1e-12);
  const lsys::geom::Vec3 d = g.segments[1].end - g.segments[1].start;
  CHECK((d - lsys::geom::Vec3(-std::sqrt(0.5), 0, std::sqrt(0.5))).norm() < 1e-12);
  fs::remove_all(dir);
}

TEST_CASE("cpfg's colour indices read the colour map; ';' and ',' step by the increment") {
  const fs::path dir = lsys::test::fresh_dir("cpfg-colours");
  std::string map;
  for (int i = 0; i < 256; ++i) map += {static_cast<char>(i), static_cast<char>(255 - i), '\7'};
  lsys::test::write_file(dir / "plant.map", map);
  lsys::test::write_file(dir / "specifications", "\tcpfg -m plant.map plant.l plant.v\n");
  object(dir, "initial color: 10\ncolor increment: 2\n", "F ; F , , F ;(200) F , (1) F");
  const lsys::geom::Geometry g = draw(dir);
  REQUIRE(g.segments.size() == 5);
  const int expected[] = {10, 12, 8, 200, 1};
  for (int k = 0; k < 5; ++k) {
    CHECK(g.segments[k].color.r == doctest::Approx(expected[k] / 255.0));
    CHECK(g.segments[k].color.g == doctest::Approx((255 - expected[k]) / 255.0));
  }
  fs::remove_all(dir);
}

TEST_CASE("a cpfg surface is drawn in the turtle's frame, scaled, and moves it to its end") {
  const fs::path dir = lsys::test::fresh_dir("cpfg-surface");
  // One flat patch: x from -0.5 to 0.5 across, y from 0 to 1 along the heading; end point
  // at y = 1. SIZE 1 becomes 2 in the view file, times 3 in the string: 6 long, 6 wide.
  std::string s =
      "-0.5 0.5 0 1 0 0\nCONTACT POINT X: 0 Y: 0 Z: 0\nEND POINT X: 0 Y: 1 Z: 0\n"
      "HEADING X: 0 Y: 1 Z: 0\nUP X: 0 Y: 0 Z: -1\nSIZE: 1\nleaf\n"
      "TOP COLOR: 0 DIFFUSE: 0 BOTTOM COLOR: 0 DIFFUSE: 0\nAL: ~ A: ~ AR: ~\nL: ~ R: ~\n"
      "BL: ~ B: ~ BR: ~\n";
  for (int i = 0; i < 4; ++i, s += "\n")
    for (int j = 0; j < 4; ++j)
      s += std::to_string(-0.5 + j / 3.0) + " " + std::to_string(i / 3.0) + " 0 ";
  lsys::test::write_file(dir / "leaf.s", s);
  object(dir, "surface: s leaf.s 2 2 2\n", "~s(3) F");
  const lsys::geom::Geometry g = draw(dir);
  REQUIRE(g.polygons.size() == 4);  // 2 x 2 quadrilaterals
  double lo = 1e9, hi = -1e9, wide = 0;
  for (const auto& p : g.polygons)
    for (const auto& v : p.vertices) {
      CHECK(std::abs(v.y()) < 1e-9);  // in cpfg's X-Y plane
      lo = std::min(lo, v.z());
      hi = std::max(hi, v.z());
      wide = std::max(wide, std::abs(v.x()));
    }
  CHECK(lo == doctest::Approx(0).epsilon(1e-6));
  CHECK(hi == doctest::Approx(6).epsilon(1e-6));
  CHECK(wide == doctest::Approx(3).epsilon(1e-6));
  REQUIRE(g.segments.size() == 1);
  CHECK((g.segments[0].start - lsys::geom::Vec3(0, 0, 6)).norm() < 1e-9);
  fs::remove_all(dir);
}

TEST_CASE("@Gs, @Gc(n), @Ge(n): n pieces between points, round ones a chain of segments") {
  const fs::path dir = lsys::test::fresh_dir("cpfg-cylinder");
  object(dir, "initial line width: 1\nline style: cylinder\ncontour sides: 6\n",
         "@Gs f(2) @Gc(3) f(2) @Ge(2)");
  lsys::geom::Geometry g = draw(dir);
  CHECK(g.polygons.empty());
  REQUIRE(g.segments.size() == 3 + 2);  // f moves; the cylinder draws
  for (std::size_t k = 0; k < g.segments.size(); ++k) {
    CHECK(g.segments[k].radius == doctest::Approx(0.5));
    CHECK(g.segments[k].parent == static_cast<std::int32_t>(k) - 1);  // one tube
    CHECK(std::hypot(g.segments[k].end.x(), g.segments[k].end.y()) < 1e-9);
  }
  CHECK(g.segments.back().end.z() == doctest::Approx(4));
  // With a contour (a closed B-spline on the diamond of radius 1): 6 quadrilaterals a ring,
  // each point inside the control points' hull, scaled by the radius 0.5.
  lsys::test::write_file(dir / "c.con",
                         "cver 1 1\nname: c\npoints: 4 4\ntype: closed\n1 0 0 1\n0 1 0 1\n"
                         "-1 0 0 1\n0 -1 0 1\n");
  object(dir, "initial line width: 1\nline style: cylinder\ncontour sides: 6\ncontour: 1 c.con\n",
         "@#(1) @Gs f(2) @Gc(3) f(2) @Ge(2)");
  g = draw(dir);
  CHECK(g.segments.empty());
  CHECK(g.polygons.size() == (3 + 2) * 6);
  for (const auto& p : g.polygons)
    for (const auto& v : p.vertices) {
      CHECK(std::abs(v.x()) + std::abs(v.y()) <= 0.5 + 1e-9);
      CHECK(std::hypot(v.x(), v.y()) >= 0.5 / 6);  // the B-spline of the diamond stays out
    }
  fs::remove_all(dir);
}

TEST_CASE("cpfg's queries answer in cpfg's frame: H is +Y, L is -X and U is -Z at the start") {
  lsys::Compilation c = lsys::test::compile_cpfg(
      "Lsystem: 1\nAxiom: ?H(0,0,0)?U(0,0,0)?L(0,0,0)\n?H(x,y,z) --> H(x,y,z)\n"
      "?U(x,y,z) --> U(x,y,z)\n?L(x,y,z) --> L(x,y,z)\nendlsystem\n");
  REQUIRE(c.program.has_value());
  lsys::grow::Options o;
  o.derive.steps = 1;
  std::ostringstream s;
  lsys::derive::write_text(s, *c.program, lsys::grow::derive(*c.program, o).string);
  CHECK(lsys::test::without_blanks(s.str()) == "H(0,1,0)U(0,0,-1)L(-1,0,0)");
}

TEST_CASE("a gallery's names are function ids where cpfg's window draws, 0 under cpfg -g") {
  const fs::path dir = lsys::test::fresh_dir("cpfg-gallery");
  lsys::test::write_file(dir / "one.fset",
                         "funcgalleryver 1 1\nitems: 1\nfver 1 1\nname: grow\nsamples: 0\n"
                         "flip: off\npoints: 4\n0 1\n0.333333 1\n0.666667 1\n1 1\n");
  lsys::test::write_file(dir / "plant.v", "function set: one.fset\n");
  const auto derived = [&](const std::string& source, bool window) {
    lsys::test::write_file(dir / "plant.l", source);
    lsys::CompileOptions options;
    options.cpfg_window = window;
    lsys::Compilation c = lsys::compile_file((dir / "plant.l").string(), options);
    INFO(lsys::test::diagnostics_text(c));
    REQUIRE(c.program.has_value());
    std::ostringstream s;
    lsys::derive::write_text(s, *c.program, lsys::derive::derive(*c.program, {}).string);
    return lsys::test::without_blanks(s.str());
  };
  for (const bool window : {false, true}) {
    CAPTURE(window);
    CHECK(derived("Lsystem: 1\nAxiom: A(func(grow, 0.5))\nendlsystem\n", window) ==
          (window ? "A(1)" : "A(0)"));
    // The names are defined as cpfg defines them for its preprocessor: a file may #undef
    // one and make it a macro of its own.
    CHECK(derived("#undef grow\n#define grow(x) (2 * func(1, x))\n"
                  "Lsystem: 1\nAxiom: A(grow(0.5))\nendlsystem\n",
                  window) == "A(2)");
  }
  fs::remove_all(dir);
}

TEST_CASE("an animate file's frames are the derivation steps render --steps draws") {
  const fs::path dir = lsys::test::fresh_dir("cpfg-animate");
  lsys::test::write_file(dir / "plant.l",
                         "Lsystem: 1\nderivation length: 10\nAxiom: F\nendlsystem\n");
  const auto frames = [&](const std::string& animate) {
    lsys::test::write_file(dir / "plant.a", animate);
    lsys::Compilation c = lsys::compile_file((dir / "plant.l").string());
    REQUIRE(c.program.has_value());
    return c.program->view.frames;
  };
  using F = std::vector<std::uint32_t>;
  // From 2 by 3 up to the derivation length (-1).
  CHECK(frames("double buffer: on\nfirst frame: 2\nlast frame: -1\nstep: 3\n") == F{2, 5, 8});
  // A last frame past the derivation length stops at it; one before the first is the first.
  CHECK(frames("first frame: 9\nlast frame: 40\n") == F{9, 10});
  CHECK(frames("first frame: 4\nlast frame: 1\n") == F{4});
  CHECK(frames("frame intervals: 1-4 step 2, 7 rotate 0 10 0\n") == F{1, 3, 7});
  fs::remove_all(dir);
}

TEST_CASE("a torque rolls the turtle about its heading, its up turning away from the torque") {
  const fs::path dir = lsys::test::fresh_dir("cpfg-torque");
  // cpfg's U (0,0,-1) and D = T across H times 0.5, (0.5,0,0): U x D has length 0.5, so U
  // turns by 0.5 rad about H = +Y, away from D: (-sin 0.5, 0, -cos 0.5). Our U is cpfg's -U
  // in our frame (x, -z, y): (sin 0.5, -cos 0.5, 0). The axis keeps its course.
  object(dir, "torque: T: 1,0,0 E: 0.5\n", "F");
  const lsys::geom::Geometry g = draw(dir);
  REQUIRE(g.segments.size() == 1);
  const lsys::geom::Vec3 up = g.segments[0].frame_start.up;
  CHECK((up - lsys::geom::Vec3(std::sin(0.5), -std::cos(0.5), 0)).norm() < 1e-9);
  CHECK((g.segments[0].end - lsys::geom::Vec3(0, 0, 1)).norm() < 1e-12);
  fs::remove_all(dir);
}

TEST_CASE("twist of cylinders turns a cylinder's cross-section with the turtle's roll") {
  const fs::path dir = lsys::test::fresh_dir("cpfg-twist");
  lsys::test::write_file(dir / "c.con",
                         "cver 1 1\nname: c\npoints: 4 4\ntype: closed\n1 0 0 1\n0 1 0 1\n"
                         "-1 0 0 1\n0 -1 0 1\n");
  const std::string view = "line style: cylinder\ncontour sides: 6\ncontour: 1 c.con\n";
  for (const bool twist : {false, true}) {
    CAPTURE(twist);
    // One ring from the start to the end, the turtle rolled 90 degrees between them: the
    // end ring's first point is the start ring's turned a quarter about the axis, or not.
    object(dir, view + (twist ? "twist of cylinders: on\n" : ""), "@#(1) @Gs f(2) /(90) @Gc(1)");
    const lsys::geom::Geometry g = draw(dir);
    REQUIRE(!g.polygons.empty());
    const auto& v = g.polygons[0].vertices;
    const double x0 = v[0].x(), y0 = v[0].y(), x1 = v[1].x(), y1 = v[1].y();
    CHECK(std::hypot(x1, y1) == doctest::Approx(std::hypot(x0, y0)));
    if (twist)
      CHECK(std::abs(x0 * x1 + y0 * y1) < 1e-9);
    else
      CHECK(std::hypot(x1 - x0, y1 - y0) < 1e-9);
  }
  fs::remove_all(dir);
}

TEST_CASE("the view file's twist is the camera's roll, in tenths of a degree") {
  const fs::path dir = lsys::test::fresh_dir("cpfg-camera-twist");
  object(dir, "twist: 455\n", "F");
  lsys::Compilation c = lsys::compile_file((dir / "plant.l").string());
  REQUIRE(c.program.has_value());
  CHECK(c.program->view.twist == doctest::Approx(45.5));
  fs::remove_all(dir);
}
