// The camera: see camera.hpp.
#include "camera.hpp"

#include <algorithm>
#include <limits>
#include <numbers>

#include <fmt/format.h>

namespace lsys::render::detail {

Bounds bounds_of(const std::vector<float>& xyz, const char* what) {
  Bounds b;
  b.lo = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
          std::numeric_limits<double>::infinity()};
  b.hi = {-b.lo[0], -b.lo[1], -b.lo[2]};
  std::size_t n = xyz.size() / 3;
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      double v = xyz[3 * i + k];
      if (!std::isfinite(v))
        throw RenderError(fmt::format("{} {} has a non-finite coordinate", what, i));
      b.lo[k] = std::min(b.lo[k], v);
      b.hi[k] = std::max(b.hi[k], v);
    }
  }
  b.empty = n == 0;
  return b;
}

Bounds framed(Bounds b, const Options& o) {
  if (!o.frame || b.empty) return b;
  const std::array<double, 6>& f = *o.frame;
  b.lo = {f[0], f[1], f[2]};
  b.hi = {f[3], f[4], f[5]};
  return b;
}

namespace {

constexpr double kFill = 0.9;   // fraction of the image the subject spans
constexpr double kFovY = 30.0;  // perspective vertical field of view, degrees
constexpr double kDegree = std::numbers::pi / 180.0;

void view_angles(const Options& o, double& azimuth, double& elevation) {
  switch (o.view) {
    case View::Front: azimuth = 0, elevation = 0; break;
    case View::Side: azimuth = 90, elevation = 0; break;
    case View::Top: azimuth = 0, elevation = 90; break;
    case View::Iso: azimuth = 45, elevation = 30; break;
  }
  if (o.azimuth) azimuth = *o.azimuth;
  if (o.elevation) elevation = *o.elevation;
  if (!std::isfinite(azimuth) || !std::isfinite(elevation))
    throw RenderError("the view angles must be finite");
}

// The camera's unit axes in world space: toward the eye, to the right and up on screen.
struct Axes {
  Vec3 back, right, up;
};

Axes axes_of(const Options& o) {
  double azimuth = 0, elevation = 0;
  view_angles(o, azimuth, elevation);
  double a = azimuth * kDegree, e = elevation * kDegree;
  // back: from the subject toward the eye. Azimuth 0 puts the eye at -Y; turning it
  // counter-clockwise about +Z moves it toward +X.
  Vec3 back{std::sin(a) * std::cos(e), -std::cos(a) * std::cos(e), std::sin(e)};
  Vec3 right{std::cos(a), std::sin(a), 0};
  Vec3 up = cross(back, right);
  // Rolled: right and up turned about back (toward the eye), anticlockwise on the screen.
  const double c = std::cos(o.roll * kDegree), s = std::sin(o.roll * kDegree);
  const Vec3 rolled_right{c * right[0] + s * up[0], c * right[1] + s * up[1],
                          c * right[2] + s * up[2]};
  const Vec3 rolled_up{c * up[0] - s * right[0], c * up[1] - s * right[1],
                       c * up[2] - s * right[2]};
  return {back, rolled_right, rolled_up};
}

Vec3 half_extent(const Bounds& b) {
  return {0.5 * (b.hi[0] - b.lo[0]), 0.5 * (b.hi[1] - b.lo[1]), 0.5 * (b.hi[2] - b.lo[2])};
}

// A projection and the eye's distance from the centre of the subject of radius r.
struct Lens {
  std::array<double, 16> projection{};
  double dist = 0;
};

Lens orthographic(const Bounds& b, const Axes& x, double r, double w, double h) {
  // The extents of the box's eight corners along the screen axes.
  double ex = 0, ey = 0;
  if (!b.empty) {
    Vec3 half = half_extent(b);
    for (int k = 0; k < 3; ++k) {
      ex += 2 * half[k] * std::abs(x.right[k]);
      ey += 2 * half[k] * std::abs(x.up[k]);
    }
  }
  double tiny = 1e-12 * r;
  double scale = 0;  // pixels per world unit
  if (ex > tiny) scale = kFill * w / ex;
  if (ey > tiny) scale = scale > 0 ? std::min(scale, kFill * h / ey) : kFill * h / ey;
  if (scale <= 0) scale = kFill * std::min(w, h) / (2 * r);
  double hw = 0.5 * w / scale, hh = 0.5 * h / scale;
  Lens l;
  l.dist = 2 * r;
  double znear = l.dist - 1.01 * r;
  double zfar = l.dist + 1.01 * r;
  // glOrtho(-hw, hw, -hh, hh, znear, zfar)
  l.projection = {1 / hw,
                  0,
                  0,
                  0,
                  0,
                  1 / hh,
                  0,
                  0,
                  0,
                  0,
                  -2 / (zfar - znear),
                  0,
                  0,
                  0,
                  -(zfar + znear) / (zfar - znear),
                  1};
  return l;
}

Lens perspective(double r, double w, double h) {
  double ty = std::tan(0.5 * kFovY * kDegree), tx = ty * w / h;
  double t = kFill * std::min(tx, ty);
  Lens l;
  l.dist = r / std::sin(std::atan(t));
  double znear = std::max(l.dist - 1.01 * r, 1e-3 * l.dist);
  double zfar = l.dist + 1.01 * r;
  // glFrustum(-znear tx, znear tx, -znear ty, znear ty, znear, zfar)
  l.projection = {1 / tx,
                  0,
                  0,
                  0,
                  0,
                  1 / ty,
                  0,
                  0,
                  0,
                  0,
                  -(zfar + znear) / (zfar - znear),
                  -1,
                  0,
                  0,
                  -2 * zfar * znear / (zfar - znear),
                  0};
  return l;
}

}  // namespace

Camera make_camera(const Bounds& b, const Options& o) {
  const auto [back, right, up] = axes_of(o);
  Vec3 centre{0, 0, 0};
  double radius = 0;
  if (!b.empty) {
    for (int k = 0; k < 3; ++k) centre[k] = 0.5 * (b.lo[k] + b.hi[k]);
    Vec3 half = half_extent(b);
    radius = std::sqrt(dot(half, half));
  }
  // A subject without extent (one point) is framed as if it had a unit radius.
  double r = radius > 0 ? radius : 1.0;
  double w = o.width, h = o.height;
  const Lens lens = o.projection == Projection::Orthographic
                        ? orthographic(b, {back, right, up}, r, w, h)
                        : perspective(r, w, h);
  Camera c;
  c.projection = lens.projection;
  const double dist = lens.dist;
  Vec3 eye{centre[0] + dist * back[0], centre[1] + dist * back[1], centre[2] + dist * back[2]};
  // Rows: right, up, back; translation moves the eye to the origin.
  c.modelview = {right[0], up[0], back[0], 0, right[1],         up[1],         back[1],         0,
                 right[2], up[2], back[2], 0, -dot(right, eye), -dot(up, eye), -dot(back, eye), 1};
  // The light comes from above, in front of and to the left of the subject, as the camera
  // sees it (so every view is lit alike).
  Vec3 l{-0.45 * right[0] + 0.60 * up[0] + 0.66 * back[0],
         -0.45 * right[1] + 0.60 * up[1] + 0.66 * back[1],
         -0.45 * right[2] + 0.60 * up[2] + 0.66 * back[2]};
  c.light = normalized(l);
  return c;
}

}  // namespace lsys::render::detail
