// Cross-section and cylinder fits on points built in code.
#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Geometry>

#include "section.hpp"
#include "support.hpp"

namespace {

using Eigen::Vector3d;

// Points on the cylinder of axis (origin, unit d) and radius r, over `length` along it and
// the angles [a0, a1] around it (from e1 towards e2), with Gaussian radial noise.
std::vector<Vector3d> arc(const Vector3d& origin, const Vector3d& d, double r, double length,
                          double a0, double a1, double noise, std::mt19937& rng) {
  const Vector3d helper = std::abs(d.z()) < 0.9 ? Vector3d::UnitZ() : Vector3d::UnitX();
  const Vector3d e1 = d.cross(helper).normalized(), e2 = d.cross(e1);
  std::normal_distribution<double> g(0, noise);
  std::vector<Vector3d> pts;
  for (double t = 0; t <= length; t += 0.01)
    for (double a = a0; a <= a1; a += 0.15) {
      const double rr = r + g(rng);
      pts.push_back(origin + t * d + rr * (std::cos(a) * e1 + std::sin(a) * e2));
    }
  return pts;
}

}  // namespace

TEST_CASE("section: a full ring is a closed contour of the right radius and center") {
  std::mt19937 rng(5);
  const auto pts = arc({1, 2, 3}, Vector3d::UnitZ(), 0.1, 0.05, 0, 2 * std::numbers::pi, 0.001, rng);
  const auto s = lsys::extract::fit_section(pts, Vector3d::UnitZ());
  CHECK(s.closed);
  CHECK(s.radius == doctest::Approx(0.1).epsilon(0.03));
  CHECK((s.center - Vector3d(1, 2, 3.025)).head<2>().norm() < 0.003);
}

TEST_CASE("section: a cylinder fit corrects a tilted axis on a partial arc") {
  // A horizontal limb seen from below (the lower 160 degrees), 19 cm of it; the axis given
  // is 15 degrees off, as one from two noisy section centers.
  std::mt19937 rng(6);
  const Vector3d d = Vector3d(0, -1, 0.03).normalized(), origin(0, 0, 2);
  const double r = 0.05;
  const double a0 = std::numbers::pi + 0.35, a1 = 2 * std::numbers::pi - 0.35;
  const auto pts = arc(origin, d, r, 0.19, a0, a1, 0.002, rng);
  const Vector3d tilted = Eigen::AngleAxisd(15 * std::numbers::pi / 180, Vector3d::UnitX()) * d;
  const Vector3d at = origin + 0.095 * d;
  const auto plane = lsys::extract::fit_section(pts, tilted);
  const auto cylinder = lsys::extract::fit_cylinder(pts, tilted, at);
  const auto off_axis = [&](const Vector3d& p) { return ((p - origin) - (p - origin).dot(d) * d).norm(); };
  CHECK(off_axis(cylinder.center) < 0.004);
  CHECK(std::abs((cylinder.center - at).dot(d)) < 0.01);
  CHECK(cylinder.radius == doctest::Approx(r).epsilon(0.08));
  // Across the tilted axis the arc is smeared: its circle is off by more than 1 cm.
  CHECK(off_axis(plane.center) + std::abs(plane.radius - r) > 0.01);
}
