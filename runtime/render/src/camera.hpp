// The camera that frames a subject's bounding box, as GL matrices and a light direction.
//
// Camera conventions (world Z up): azimuth 0 looks from -Y toward +Y with +X to the right;
// positive azimuth turns the camera counter-clockwise seen from above (90: from +X, +Y to the
// right); elevation raises it (90: looking down -Z, +Y up on screen). Orthographic framing
// fits the projected bounding box into the central 90% of the image (a 5% margin on each side
// of the limiting direction) and centres it; perspective uses a 30 degree vertical field of
// view and fits the bounding sphere the same way.
#pragma once

#include <array>
#include <cmath>
#include <vector>

#include "lsys/render/render.hpp"

namespace lsys::render::detail {

using Vec3 = std::array<double, 3>;

inline double dot(const Vec3& a, const Vec3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
inline Vec3 normalized(const Vec3& a) {
  double n = std::sqrt(dot(a, a));
  return n > 0 ? Vec3{a[0] / n, a[1] / n, a[2] / n} : Vec3{0, 0, 0};
}

struct Bounds {
  Vec3 lo{0, 0, 0}, hi{0, 0, 0};
  bool empty = true;
};

// A camera as GL matrices (column-major) plus the light direction in world space.
struct Camera {
  std::array<double, 16> modelview{};
  std::array<double, 16> projection{};
  Vec3 light{0, 0, 1};  // unit vector toward the light
};

// The bounding box of the finite points; throws on a non-finite one.
Bounds bounds_of(const std::vector<float>& xyz, const char* what);
// The box to frame: the subject's, or the one the options ask for.
Bounds framed(Bounds b, const Options& o);
// The camera that frames `b` as the options ask.
Camera make_camera(const Bounds& b, const Options& o);

}  // namespace lsys::render::detail
