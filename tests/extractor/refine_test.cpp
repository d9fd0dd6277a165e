// Skeleton refinement on skeletons built in code: radii along chains.
#include "refine.hpp"
#include "support.hpp"

namespace {

using lsys::extract::SkeletonNode;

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
  s = chain({0.04, 0.04, 0.04, 0.04, 0.04, 0.04, 0.04, 0.04, 0.04, 0.04, 0.04, 0.2, 0.2, 0.2,
             0.2, 0.2});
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
