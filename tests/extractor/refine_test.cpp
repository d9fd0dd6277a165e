// Skeleton refinement on skeletons built in code: radii along chains, thin twigs' radii
// refitted to their points.
#include "refine.hpp"

#include <cmath>
#include <numeric>
#include <random>

#include <Eigen/Geometry>

#include "support.hpp"

namespace {

using lsys::core::SkeletonNode;

std::vector<SkeletonNode> chain(const std::vector<double>& radii) {
  std::vector<SkeletonNode> s;
  for (std::size_t i = 0; i < radii.size(); ++i) {
    SkeletonNode n;
    n.position = Eigen::Vector3d(0, 0, 0.1 * static_cast<double>(i));
    n.radius = radii[i];
    n.parent = static_cast<std::ptrdiff_t>(i) - 1;
    s.push_back(n);
  }
  return s;
}

}  // namespace

TEST_CASE("refine: sections too small to measure take their chain's radius") {
  // A tip chain whose last sections held one point each (radius 0): a running median over
  // them would be 0, and every node above a 0 would be capped to 0.
  auto s = chain({0.05, 0.05, 0.05, 0, 0, 0});
  lsys::extract::smooth(s, 1, 1.0);
  for (const auto& n : s) CHECK(n.radius == doctest::Approx(0.05));
  // Between measured sections, the unmeasured ones take the median of those near them, and
  // the cap keeps the branch no thicker than what carries it.
  s = chain({0.06, 0.06, 0, 0.04, 0.04, 0.04, 0.04});
  lsys::extract::smooth(s, 1, 1.0);
  for (const auto& n : s) CHECK(n.radius > 0);
  CHECK(s.back().radius == doctest::Approx(0.04));
  for (std::size_t i = 1; i < s.size(); ++i) CHECK(s[i].radius <= s[i - 1].radius + 1e-12);
}

TEST_CASE("refine: a measured radius is not capped by a thinner stretch below it") {
  // A stem of radius 0.1 shaded for five sections (more than the running median takes out)
  // down to an arc fitted at 0.03: capped by its ancestors, the stem above would keep 0.03 to
  // its top.
  auto s = chain({0.1, 0.1, 0.1, 0.1, 0.03, 0.03, 0.03, 0.03, 0.03, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1});
  lsys::extract::smooth(s, 1, 0.05);
  CHECK(s.back().radius == doctest::Approx(0.1));
  CHECK(s[11].radius == doctest::Approx(0.1));
  // A wide section on a thinner branch (leaves fitted as a section) takes the largest radius
  // of its ten nearest ancestors.
  s = chain(
      {0.04, 0.04, 0.04, 0.04, 0.04, 0.04, 0.04, 0.04, 0.04, 0.04, 0.04, 0.2, 0.2, 0.2, 0.2, 0.2});
  lsys::extract::smooth(s, 1, 0.05);
  for (const auto& n : s) CHECK(n.radius == doctest::Approx(0.04));
  // Below `measured`, the cap holds: a twig does not thicken above a thin stretch.
  s = chain({0.01, 0.01, 0.01, 0.01, 0.003, 0.003, 0.003, 0.003, 0.003, 0.01, 0.01, 0.01, 0.01,
             0.01, 0.01});
  lsys::extract::smooth(s, 1, 0.05);
  CHECK(s.back().radius == doctest::Approx(0.003));
}

TEST_CASE("refine: the nodes at a thick branch's end move onto its axis") {
  // A stem of radius 0.1 along z whose last two sections (partial rings at its open end) sit
  // 4 and 9 cm to one side.
  auto s = chain(std::vector<double>(10, 0.1));
  s[8].position.x() = 0.04;
  s[9].position.x() = 0.09;
  lsys::extract::straighten_tips(s, 4);
  for (const auto& n : s) CHECK(std::abs(n.position.x()) < 1e-9);
  CHECK(s[9].position.z() == doctest::Approx(0.9));
  // A twig's end (radius 2 mm, nodes 0.1 m apart) is left as it is.
  s = chain(std::vector<double>(10, 0.002));
  s[9].position.x() = 0.05;
  lsys::extract::straighten_tips(s, 4);
  CHECK(s[9].position.x() == doctest::Approx(0.05));
}

namespace {

// `count` points on a cylinder of `radius` about the segment ab, on the halves that face
// three scanners around it (120 degrees apart across ab), each with range noise along its
// view.
void twig_points(std::vector<Eigen::Vector3f>& out, const Eigen::Vector3d& a,
                 const Eigen::Vector3d& b, double radius, int count, std::mt19937& rng) {
  const Eigen::Vector3d d = (b - a).normalized();
  const Eigen::Vector3d e1 = (Eigen::Vector3d::UnitX() - d.x() * d).normalized(), e2 = d.cross(e1);
  std::uniform_real_distribution<double> t(0, 1), angle(-1.4, 1.4);
  std::normal_distribution<double> noise(0, 0.001);
  for (int i = 0; i < count; ++i) {
    const double view = 2.0944 * (i % 3), w = view + angle(rng);
    const Eigen::Vector3d p = a + t(rng) * (b - a) + radius * (std::cos(w) * e1 + std::sin(w) * e2);
    out.push_back((p + noise(rng) * (std::cos(view) * e1 + std::sin(view) * e2)).cast<float>());
  }
}

std::vector<std::uint32_t> all(std::size_t n) {
  std::vector<std::uint32_t> v(n);
  std::iota(v.begin(), v.end(), 0u);
  return v;
}

}  // namespace

TEST_CASE("refine: a thin twig's radius is fitted over the points of its straight stretch") {
  // A twig of radius 3 mm, 7 points per 2 cm section with 1 mm of range noise: its sections
  // were fitted 1.5 times too wide.
  auto s = chain(std::vector<double>(21, 0.0045));
  for (std::size_t i = 0; i < s.size(); ++i) s[i].position.z() = 0.02 * static_cast<double>(i);
  std::mt19937 rng(11);
  std::vector<Eigen::Vector3f> cloud;
  twig_points(cloud, s.front().position, s.back().position, 0.003, 140, rng);
  lsys::extract::refit_stretches(s, cloud, all(cloud.size()), {0.02, 0.004, 0.05}, 1);
  for (std::size_t i = 2; i + 2 < s.size(); ++i) {
    INFO("node " << i << " radius " << s[i].radius);
    CHECK(std::abs(s[i].radius - 0.003) < 0.1 * 0.003);
  }
}

TEST_CASE("refine: a tip moves out to where its branch's points end") {
  // The twig's last section sat inside its last layer: its points go on 1 cm past the tip
  // node at 0.4. The tip moves there (to 1.5 mm, the points' spacing along the twig); the
  // nodes before it stay.
  auto s = chain(std::vector<double>(21, 0.0045));
  for (std::size_t i = 0; i < s.size(); ++i) s[i].position.z() = 0.02 * static_cast<double>(i);
  std::mt19937 rng(14);
  std::vector<Eigen::Vector3f> cloud;
  twig_points(cloud, s.front().position, Eigen::Vector3d(0, 0, 0.41), 0.003, 280, rng);
  lsys::extract::refit_stretches(s, cloud, all(cloud.size()), {0.02, 0.004, 0.05}, 1);
  CHECK(s.back().position.z() == doctest::Approx(0.41).epsilon(0.0015 / 0.41));
  CHECK(s.back().position.head<2>().norm() < 1e-9);
  for (std::size_t i = 0; i + 1 < s.size(); ++i)
    CHECK(s[i].position.z() == doctest::Approx(0.02 * static_cast<double>(i)));
}

TEST_CASE("refine: a refitted twig is no thicker than what carries it") {
  // A stem of radius 2.5 mm with no points near it, and a twig turning 60 degrees off it
  // whose points lie on a cylinder of 3 mm: the twig keeps 2.5 mm.
  auto s = chain(std::vector<double>(11, 0.0025));
  for (std::size_t i = 0; i < s.size(); ++i) s[i].position.z() = 0.02 * static_cast<double>(i);
  const Eigen::Vector3d top = s.back().position, d(std::sin(1.05), 0, std::cos(1.05));
  for (int k = 1; k <= 10; ++k) {
    SkeletonNode n;
    n.position = top + 0.02 * k * d;
    n.radius = 0.002;
    n.parent = static_cast<std::ptrdiff_t>(s.size()) - 1;
    s.push_back(n);
  }
  std::mt19937 rng(12);
  std::vector<Eigen::Vector3f> cloud;
  twig_points(cloud, top + 0.02 * d, s.back().position, 0.003, 70, rng);
  lsys::extract::refit_stretches(s, cloud, all(cloud.size()), {0.02, 0.004, 0.05}, 1);
  for (std::size_t i = 0; i < 11; ++i) CHECK(s[i].radius == doctest::Approx(0.0025));
  for (std::size_t i = 11; i < s.size(); ++i) CHECK(s[i].radius <= 0.0025 + 1e-12);
  CHECK(s[15].radius > 0.002);
}

TEST_CASE("refine: a thick branch's nodes move onto the axis of the cylinder through its points") {
  // A stem of radius 5 cm scanned from one side only: its sections, half rings, were centred
  // 2.5 cm off the axis, towards the scanner.
  auto s = chain(std::vector<double>(11, 0.05));
  for (auto& n : s) n.position.x() = 0.025;
  std::mt19937 rng(13);
  std::vector<Eigen::Vector3f> cloud;
  std::uniform_real_distribution<double> z(0, 1), angle(-1.4, 1.4);
  std::normal_distribution<double> noise(0, 0.002);
  for (int i = 0; i < 4000; ++i) {
    const double w = angle(rng);
    cloud.emplace_back(static_cast<float>(0.05 * std::cos(w) + noise(rng)),
                       static_cast<float>(0.05 * std::sin(w)), static_cast<float>(z(rng)));
  }
  lsys::extract::refit_stretches(s, cloud, all(cloud.size()), {0.02, 0.004, 0.25}, 1);
  for (std::size_t i = 1; i < s.size(); ++i) {
    INFO("node " << i << " at " << s[i].position.transpose());
    CHECK(s[i].position.head<2>().norm() < 0.005);
    CHECK(s[i].position.z() == doctest::Approx(0.1 * static_cast<double>(i)).epsilon(0.01));
  }
}
