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
  lsys::extract::smooth(s, 1);
  for (const auto& n : s) CHECK(n.radius == doctest::Approx(0.05));
  // Between measured sections, the unmeasured ones take the median of those near them, and
  // the cap keeps the branch no thicker than what carries it.
  s = chain({0.06, 0.06, 0, 0.04, 0.04, 0.04, 0.04});
  lsys::extract::smooth(s, 1);
  for (const auto& n : s) CHECK(n.radius > 0);
  CHECK(s.back().radius == doctest::Approx(0.04));
  for (std::size_t i = 1; i < s.size(); ++i) CHECK(s[i].radius <= s[i - 1].radius + 1e-12);
}
