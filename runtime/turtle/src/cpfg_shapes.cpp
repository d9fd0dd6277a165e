// The shapes cpfg's turtle draws besides segments and polygons: Bezier surfaces (~X), discs
// (@o, @c) and generalized cylinders (@Gs, @Gc, @Ge) with their contours (@#), all made of
// quadrilaterals; and the pixel widths of cpfg's default line style, made lengths at the end.
#include <algorithm>
#include <cmath>

#include "machine.hpp"

namespace lsys::turtle::detail {

namespace {

using geom::Vec3;

constexpr double kPixelWindow = 500;  // the size of cpfg's window, to which pixel widths refer
constexpr std::uint32_t kDiscSides = 16;
constexpr int kContourSamples = 64;  // per B-spline piece, to measure its length

double bernstein(int i, double t) {
  const double s = 1 - t;
  switch (i) {
    case 0: return s * s * s;
    case 1: return 3 * t * s * s;
    case 2: return 3 * t * t * s;
    default: return t * t * t;
  }
}

Vec3 bspline(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3, double t) {
  const double s = 1 - t;
  return (p0 * (s * s * s) + p1 * (3 * t * t * t - 6 * t * t + 4) +
          p2 * (-3 * t * t * t + 3 * t * t + 3 * t + 1) + p3 * (t * t * t)) /
         6;
}

// Points `count` apart in arc length along the polyline `dense`, both ends included.
std::vector<Vec3> resample(const std::vector<Vec3>& dense, std::uint32_t count) {
  std::vector<double> at(dense.size(), 0);
  for (std::size_t i = 1; i < dense.size(); ++i)
    at[i] = at[i - 1] + (dense[i] - dense[i - 1]).norm();
  std::vector<Vec3> out;
  std::size_t k = 1;
  for (std::uint32_t j = 0; j <= count; ++j) {
    const double want = at.back() * j / count;
    while (k + 1 < at.size() && at[k] < want) ++k;
    const double span = at[k] - at[k - 1];
    const double u = span > 0 ? std::clamp((want - at[k - 1]) / span, 0.0, 1.0) : 0;
    out.push_back(dense[k - 1] + (dense[k] - dense[k - 1]) * u);
  }
  return out;
}

}  // namespace

void Turtle::add_polygon(geom::Polygon p) {
  if (keeps_) add(geometry_.polygons, std::move(p));
}

// A quadrilateral (or less, where corners meet) of the current colour.
void Turtle::quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  geom::Polygon p{{}, state_.colour};
  for (const Vec3* v : {&a, &b, &c, &d})
    if (p.vertices.empty() || (p.vertices.back() - *v).norm() > 1e-12) p.vertices.push_back(*v);
  if (p.vertices.size() > 2 && (p.vertices.front() - p.vertices.back()).norm() <= 1e-12)
    p.vertices.pop_back();
  if (p.vertices.size() >= 3) add_polygon(std::move(p));
}

// '~X', '~X(s)', '~X(sx, sy, sz)': the surface's x along L, y along H and z along U (cpfg's
// L and U), scaled; the turtle then moves to the surface's end point.
void Turtle::cpfg_surface(char id, const double* args, std::uint32_t n) {
  const auto& surfaces = p_.view.surfaces;
  const auto found = std::find_if(surfaces.begin(), surfaces.end(),
                                  [&](const ir::CpfgSurface& s) { return s.id == id; });
  if (found == surfaces.end()) return;
  const double k = state_.cpfg.scale;
  const Vec3 size = n == 0  ? Vec3(k, k, k)
                    : n < 3 ? Vec3(args[0], args[0], args[0]) * k
                            : Vec3(args[0], args[1], args[2]) * k;
  if (size.x() == 0 || size.y() == 0 || size.z() == 0) return;
  const geom::Frame& f = state_.frame;
  const Vec3 o = state_.position;
  const auto place = [&](const ir::Point3& p) {
    return Vec3(o + f.left * (size.x() * p[0]) + f.heading * (size.y() * p[1]) -
                f.up * (size.z() * p[2]));
  };
  const std::uint32_t s = found->s, t = found->t;
  std::vector<Vec3> grid((s + 1) * (t + 1));
  for (const auto& patch : found->patches) {
    for (std::uint32_t a = 0; a <= s; ++a)
      for (std::uint32_t b = 0; b <= t; ++b) {
        ir::Point3 p{0, 0, 0};
        for (int i = 0; i < 4; ++i)
          for (int j = 0; j < 4; ++j) {
            const double w = bernstein(i, double(a) / s) * bernstein(j, double(b) / t);
            for (int c = 0; c < 3; ++c) p[c] += w * patch[4 * i + j][c];
          }
        grid[a * (t + 1) + b] = place(p);
      }
    for (std::uint32_t a = 0; a < s; ++a)
      for (std::uint32_t b = 0; b < t; ++b)
        quad(grid[a * (t + 1) + b], grid[(a + 1) * (t + 1) + b], grid[(a + 1) * (t + 1) + b + 1],
             grid[a * (t + 1) + b + 1]);
  }
  const double along = (n > 0 ? args[0] : 1) * k;
  const ir::Point3& e = found->end;
  state_.position = o + (f.left * e[0] + f.heading * e[1] - f.up * e[2]) * along;
}

void Turtle::cpfg_disc(const Vec3& centre, const Vec3& normal, double diameter) {
  if (!keeps_ || diameter <= 0) return;
  const Vec3 nz = normal.normalized();
  const Vec3 a = nz.unitOrthogonal(), b = nz.cross(a);
  geom::Polygon p{{}, state_.colour};
  for (std::uint32_t i = 0; i < kDiscSides; ++i) {
    const double angle = 2 * M_PI * i / kDiscSides;
    p.vertices.push_back(centre + (a * std::cos(angle) + b * std::sin(angle)) * (diameter / 2));
  }
  add_polygon(std::move(p));
}

// Contour `id` of the view file (a unit circle when there is none) at `sides` points equally
// spaced along it, the first repeated at the end when it is closed.
const std::vector<Vec3>& Turtle::cpfg_contour(std::int32_t id, std::uint32_t sides) {
  auto [it, fresh] = contours_.try_emplace({id, sides});
  if (!fresh) return it->second;
  std::vector<Vec3>& out = it->second;
  const auto& all = p_.view.contours;
  const auto found =
      std::find_if(all.begin(), all.end(), [&](const ir::CpfgContour& c) { return c.id == id; });
  if (id == 0 || found == all.end()) {
    for (std::uint32_t i = 0; i <= sides; ++i)
      out.emplace_back(std::cos(2 * M_PI * i / sides), std::sin(2 * M_PI * i / sides), 0);
    return out;
  }
  std::vector<Vec3> cp;
  for (const ir::Point3& p : found->points) cp.emplace_back(p[0], p[1], p[2]);
  const std::size_t m = cp.size();
  const std::size_t pieces = found->closed ? m : m - 3;
  std::vector<Vec3> dense;
  for (std::size_t k = 0; k < pieces; ++k)
    for (int i = 0; i < kContourSamples || (k + 1 == pieces && i == kContourSamples); ++i)
      dense.push_back(bspline(cp[k % m], cp[(k + 1) % m], cp[(k + 2) % m], cp[(k + 3) % m],
                              double(i) / kContourSamples));
  out = resample(dense, sides);
  return out;
}

// @Gc(rings) or @Ge(rings): the piece of the cylinder from the last control point to the
// turtle, along a Hermite curve whose tangents are the two headings times the chord and the
// tangent factors (@Gt), its radius half the width, going linearly from one end to the other
// and its cross-section from one contour to the other.
void Turtle::cpfg_spline_point(double rings, bool last) {
  CpfgState& c = state_.cpfg;
  SplinePoint& from = c.spline;
  SplinePoint here{!last,   state_.position, state_.frame,     state_.width,
                   c.leave, c.contour,       c.radius_tangents};
  if (!from.open) {
    from = here;
    return;
  }
  const Vec3 p1 = from.position, p2 = state_.position;
  const double d = (p2 - p1).norm();
  if (d < 1e-5) {
    from = here;
    return;
  }
  const Vec3 r1 = from.frame.heading * (d * from.leave), r2 = state_.frame.heading * (d * c.arrive);
  constexpr double kMaxRings = 10000;
  const int n = static_cast<int>(std::clamp(rings, 1.0, kMaxRings));
  const auto at = [&](double t) {
    if (n == 1) return Vec3(p1 + (p2 - p1) * t);
    const double t2 = t * t, t3 = t2 * t;
    return Vec3(p1 * (2 * t3 - 3 * t2 + 1) + p2 * (-2 * t3 + 3 * t2) + r1 * (t3 - 2 * t2 + t) +
                r2 * (t3 - t2));
  };
  const auto tangent = [&](double t) {
    if (n == 1) return Vec3((p2 - p1) / d);
    const double t2 = t * t;
    const Vec3 v = p1 * (6 * t2 - 6 * t) + p2 * (-6 * t2 + 6 * t) + r1 * (3 * t2 - 4 * t + 1) +
                   r2 * (3 * t2 - 2 * t);
    return v.norm() > 1e-12 ? Vec3(v.normalized()) : Vec3((p2 - p1) / d);
  };
  // The parameter t along the axis and the radius at ring r: a Hermite curve in (t, radius)
  // from (0, half the first width) to (1, half the second), with @Gr's tangents (leaving the
  // first point, arriving at the second; (0, 0) goes straight), their radii times the chord
  // when @Gr(1) asked for it.
  const double w1 = from.width / 2, w2 = state_.width / 2;
  const auto tangent_of = [&](std::array<double, 2> g) {
    if (g[0] == 0 && g[1] == 0) return std::array<double, 2>{1, w2 - w1};
    if (c.scale_radius_tangents) g[1] *= d;
    return g;
  };
  const std::array<double, 2> g1 = tangent_of(from.radius_tangents[1]),
                              g2 = tangent_of(c.radius_tangents[0]);
  const auto radius_at = [&](double r) {
    const double r2_ = r * r, r3 = r2_ * r;
    const double h01 = -2 * r3 + 3 * r2_, h10 = r3 - 2 * r2_ + r, h11 = r3 - r2_;
    return std::pair<double, double>{h01 + h10 * g1[0] + h11 * g2[0],
                                     w1 * (1 - h01) + w2 * h01 + h10 * g1[1] + h11 * g2[1]};
  };
  // A round cylinder (no contour at either end, or cpfg's pixel lines) is a chain of segments,
  // which the mesher makes one tube of (and the scanner reads as wood); one with a contour
  // (a leaf, a calyx) is its own surface of quadrilaterals.
  const auto& contours = p_.view.contours;
  const auto shaped = [&](std::int32_t id) {
    return id != 0 && std::any_of(contours.begin(), contours.end(),
                                  [&](const ir::CpfgContour& k) { return k.id == id; });
  };
  const bool round = p_.view.line_style == ir::CpfgLineStyle::Pixel ||
                     (!shaped(from.contour) && !shaped(c.contour));
  std::int32_t tube = from.tube;
  const std::vector<Vec3>& c1 = cpfg_contour(from.contour, c.sides);
  const std::vector<Vec3>& c2 = cpfg_contour(c.contour, c.sides);
  // The frame at each ring: the first point's carried along the axis, turned about the
  // heading at an even rate to the second point's roll when the view file asks for twist.
  std::vector<geom::Frame> frames;
  geom::Frame carried = from.frame;
  carry(carried, carried.heading, tangent(0));
  for (int i = 0; i <= n; ++i) {
    carry(carried, carried.heading, tangent(radius_at(double(i) / n).first));
    frames.push_back(carried);
  }
  double roll = 0;
  if (p_.view.twist_cylinders) {
    const geom::Frame& end = frames.back();
    roll = std::atan2(end.left.cross(state_.frame.left).dot(end.heading),
                      end.left.dot(state_.frame.left));
  }
  std::vector<Vec3> previous;
  Vec3 previous_centre = p1;
  for (int i = 0; i <= n; ++i) {
    const auto [t, radius] = radius_at(double(i) / n);
    const Vec3 centre = at(t);
    geom::Frame frame = frames[static_cast<std::size_t>(i)];
    if (roll != 0) {
      const Eigen::AngleAxisd turn(roll * i / n, frame.heading);
      frame.left = turn * frame.left;
      frame.up = turn * frame.up;
    }
    if (round) {
      if (i > 0 && keeps_) {
        const bool lateral = state_.in_new_branch && tube != geom::kNone;
        add(geometry_.segments, geom::Segment{previous_centre, centre, frame, frame,
                                              std::abs(radius), state_.colour, tube, lateral});
        tube = static_cast<std::int32_t>(geometry_.segments.size() - 1);
        state_.in_new_branch = false;
      }
      previous_centre = centre;
      continue;
    }
    std::vector<Vec3> ring;
    for (std::size_t j = 0; j < c2.size(); ++j) {
      const Vec3 q = j < c1.size() ? Vec3(c1[j] * (1 - t) + c2[j] * t) : c2[j];
      ring.push_back(centre - frame.up * (radius * q.x()) - frame.left * (radius * q.y()));
    }
    if (!previous.empty())
      for (std::size_t j = 0; j + 1 < ring.size(); ++j)
        quad(previous[j], ring[j], ring[j + 1], previous[j + 1]);
    previous = std::move(ring);
  }
  here.tube = round ? tube : geom::kNone;
  if (round) state_.last = tube;
  from = here;
}

// In cpfg's default line style widths are pixels of its window: they become lengths of the
// same share of the picture.
void Turtle::cpfg_finish() {
  if (p_.view.line_style != ir::CpfgLineStyle::Pixel || geometry_.segments.empty()) return;
  geom::Box box;
  for (const geom::Segment& s : geometry_.segments) {
    box.add(s.start);
    box.add(s.end);
  }
  for (const geom::Polygon& p : geometry_.polygons)
    for (const Vec3& v : p.vertices) box.add(v);
  const double extent = box.size().maxCoeff();
  if (!(extent > 0)) return;
  for (geom::Segment& s : geometry_.segments) s.radius *= extent / kPixelWindow;
}

}  // namespace lsys::turtle::detail
