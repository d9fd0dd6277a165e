// Cross-section fitting (see section.hpp).
#include "section.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <utility>

#include <Eigen/Dense>

namespace lsys::extract {
namespace {

using Vec2 = Eigen::Vector2d;

// The helper for a frame across the axis: +Z unless the axis is within about 25 degrees of it.
constexpr double kNearZ = 0.9;
// The contour's sectors: one per 6 points (a median over a few), 8 to 36 of them (a coarse
// polygon's perimeter falls short of the circle's; a fine one follows the noise).
constexpr std::size_t kPointsPerSector = 6;
constexpr std::size_t kMinSectors = 8;
constexpr std::size_t kMaxSectors = 36;
// Gauss-Newton steps: at most 10 (a circle or cylinder from a close start settles in a few),
// until a step moves less than 1e-9 of the scale (1 + r).
constexpr int kSteps = 10;
constexpr double kConverged = 1e-9;
// A circle fit needs 6 points (three are fitted exactly, whatever they are); its circle is
// kept when within twice the points' spread (a near-straight arc fits a huge circle).
constexpr std::size_t kMinFitPoints = 6;
constexpr double kMaxCircleSpread = 2;
// A closed contour: the points leave no gap wider than 60 degrees around the centre.
constexpr double kMaxClosedGap = std::numbers::pi / 3;
// The cylinder's points: at most about 1024 (evenly strided), as good as all of a trunk's.
constexpr std::size_t kCylinderPoints = 1024;
// Levenberg damping of the normal equations' diagonal, against a singular step.
constexpr double kDamping = 1.001;
// A cylinder needs 12 points (its five unknowns and a margin); it is kept when its axis stays
// within 30 degrees and its radius within a factor 2 of the circle's.
constexpr std::size_t kMinCylinderPoints = 12;
constexpr double kMaxAxisTurn = std::numbers::pi / 6;
constexpr double kMaxRadiusChange = 2;

// Two unit vectors across `axis`, with it a right-handed frame.
std::pair<Eigen::Vector3d, Eigen::Vector3d> across(const Eigen::Vector3d& axis) {
  const Eigen::Vector3d helper =
      std::abs(axis.z()) < kNearZ ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d e1 = axis.cross(helper).normalized();
  return {e1, axis.cross(e1)};
}

// The largest angular gap (radians) of the points around c.
double largest_gap(const std::vector<Vec2>& p, const Vec2& c) {
  std::vector<double> a(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) a[i] = std::atan2(p[i].y() - c.y(), p[i].x() - c.x());
  std::sort(a.begin(), a.end());
  double gap = a.front() + 2 * std::numbers::pi - a.back();
  for (std::size_t i = 1; i < a.size(); ++i) gap = std::max(gap, a[i] - a[i - 1]);
  return gap;
}

// The closed contour: in each of k equal sectors around c, the point at the sector's median
// distance and mean angle (robust to range noise, unlike a hull); empty when a sector is
// empty.
std::vector<Vec2> contour(const std::vector<Vec2>& p, const Vec2& c) {
  const std::size_t k =
      std::clamp<std::size_t>(p.size() / kPointsPerSector, kMinSectors, kMaxSectors);
  std::vector<std::vector<double>> dist(k);
  std::vector<Vec2> dir(k, Vec2::Zero());
  for (const Vec2& q : p) {
    const Vec2 d = q - c;
    const double a = std::atan2(d.y(), d.x()) + std::numbers::pi;
    const auto i = std::min(
        k - 1, static_cast<std::size_t>(a / (2 * std::numbers::pi) * static_cast<double>(k)));
    dist[i].push_back(d.norm());
    dir[i] += d.normalized();
  }
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < k; ++i) {
    if (dist[i].empty()) return {};
    auto mid = dist[i].begin() + static_cast<std::ptrdiff_t>(dist[i].size() / 2);
    std::nth_element(dist[i].begin(), mid, dist[i].end());
    out.push_back(c + dir[i].normalized() * *mid);
  }
  return out;
}

// Kasa's algebraic circle, refined by Gauss-Newton on the geometric distances.
bool fit_circle(const std::vector<Vec2>& p, Vec2& c, double& r) {
  Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
  for (const Vec2& q : p) {
    const Eigen::Vector3d row(q.x(), q.y(), 1);
    A += row * row.transpose();
    b += row * q.squaredNorm();
  }
  const Eigen::Vector3d s = A.ldlt().solve(b);
  if (!s.allFinite()) return false;
  c = Vec2(s.x() / 2, s.y() / 2);
  r = std::sqrt(std::max(0.0, s.z() + c.squaredNorm()));
  for (int it = 0; it < kSteps; ++it) {
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    Eigen::Vector3d g = Eigen::Vector3d::Zero();
    for (const Vec2& q : p) {
      const Vec2 d = q - c;
      const double n = d.norm();
      if (n == 0) continue;
      const Eigen::Vector3d row(-d.x() / n, -d.y() / n, -1);
      J += row * row.transpose();
      g += row * (n - r);
    }
    const Eigen::Vector3d step = J.ldlt().solve(-g);
    if (!step.allFinite()) return false;
    c += step.head<2>();
    r += step.z();
    if (step.norm() < kConverged * (1 + r)) break;
  }
  return std::isfinite(r) && r > 0;
}

}  // namespace

Section fit_section(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& axis) {
  Section s;
  if (points.empty()) return s;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& q : points) centroid += q;
  centroid /= static_cast<double>(points.size());
  s.center = centroid;
  const auto frame = across(axis);
  const Eigen::Vector3d &e1 = frame.first, &e2 = frame.second;
  std::vector<Vec2> p(points.size());
  double spread = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Eigen::Vector3d d = points[i] - centroid;
    p[i] = Vec2(d.dot(e1), d.dot(e2));
    spread = std::max(spread, p[i].norm());
  }
  auto lift = [&](const Vec2& c) { return centroid + c.x() * e1 + c.y() * e2; };
  double mean = 0;
  for (const Vec2& q : p) mean += q.norm();
  s.radius = mean / static_cast<double>(p.size());
  if (p.size() < kMinFitPoints || spread == 0) return s;
  Vec2 c;
  double r = 0;
  const bool circle =
      fit_circle(p, c, r) && r < kMaxCircleSpread * spread && c.norm() < kMaxCircleSpread * spread;
  const double gap = largest_gap(p, circle ? c : Vec2::Zero());
  if (gap < kMaxClosedGap) {
    const std::vector<Vec2> h = contour(p, circle ? c : Vec2::Zero());
    double perimeter = 0, area = 0;
    Vec2 moment = Vec2::Zero();
    for (std::size_t i = 0; i < h.size(); ++i) {
      const Vec2 &a = h[i], &b = h[(i + 1) % h.size()];
      perimeter += (b - a).norm();
      const double w = a.x() * b.y() - b.x() * a.y();
      area += w / 2;
      moment += (a + b) * w / 6;
    }
    if (h.size() >= 3 && area > 0) {
      s.center = lift(moment / area);
      s.radius = perimeter / (2 * std::numbers::pi);
      s.area_radius = std::sqrt(area / std::numbers::pi);
      s.closed = s.fitted = true;
      return s;
    }
  }
  if (circle) {
    s.center = lift(c);
    s.radius = r;
    s.fitted = true;
  }
  return s;
}

double median(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

bool refine_cylinder(const std::vector<Eigen::Vector3d>& points, Cylinder& c, double scale,
                     int iterations) {
  using Vec3 = Eigen::Vector3d;
  const std::size_t stride = std::max<std::size_t>(1, points.size() / kCylinderPoints);
  for (int it = 0; it < iterations; ++it) {
    const auto frame = across(c.axis);
    const Vec3 &e1 = frame.first, &e2 = frame.second;
    Eigen::Matrix<double, 5, 5> JtJ = Eigen::Matrix<double, 5, 5>::Zero();
    Eigen::Matrix<double, 5, 1> Jtf = Eigen::Matrix<double, 5, 1>::Zero();
    for (std::size_t i = 0; i < points.size(); i += stride) {
      const Vec3 v = points[i] - c.point;
      const double t = v.dot(c.axis);
      const Vec3 w = v - t * c.axis;
      const double n = w.norm();
      if (n == 0) continue;
      const Vec3 u = w / n;
      Eigen::Matrix<double, 5, 1> row;
      row << -u.dot(e1), -u.dot(e2), -t * u.dot(e1), -t * u.dot(e2), -1;
      const double f = n - c.radius;
      const double weight = scale > 0 ? 1 / std::sqrt(1 + (f / scale) * (f / scale)) : 1.0;
      JtJ += weight * row * row.transpose();
      Jtf += weight * row * f;
    }
    JtJ.diagonal() *= kDamping;
    const Eigen::Matrix<double, 5, 1> step = JtJ.ldlt().solve(-Jtf);
    if (!step.allFinite()) return false;
    c.point += step(0) * e1 + step(1) * e2;
    c.axis = (c.axis + step(2) * e1 + step(3) * e2).normalized();
    c.radius += step(4);
    if (step.norm() < kConverged * (1 + c.radius)) break;
  }
  return c.radius > 0 && c.point.allFinite() && c.axis.allFinite();
}

Section fit_cylinder(const std::vector<Eigen::Vector3d>& points, const Eigen::Vector3d& axis,
                     const Eigen::Vector3d& at) {
  const Section start = fit_section(points, axis);
  if (!start.fitted || start.closed || points.size() < kMinCylinderPoints) return start;
  Cylinder c{start.center, axis, start.radius};
  if (!refine_cylinder(points, c, 0, kSteps) ||
      std::abs(c.axis.dot(axis)) < std::cos(kMaxAxisTurn) ||
      c.radius > kMaxRadiusChange * start.radius || kMaxRadiusChange * c.radius < start.radius)
    return start;
  Section s = start;
  s.center = c.foot(at);
  s.radius = c.radius;
  return s;
}

}  // namespace lsys::extract
