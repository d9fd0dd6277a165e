// correct_radii: the pipe model r = a sqrt(L), worked out by hand on a stem and two twigs.
#include <doctest/doctest.h>

#include <cmath>
#include <vector>

#include "stages.hpp"

namespace {

using lsys::core::SkeletonNode;

// A 1-long stem (root 0 → node 1) and two 1-long twigs (nodes 2 and 3) from its top, with
// the given radii: node 1 carries 3 of length, each twig 1.
std::vector<SkeletonNode> fork(double stem, double twig2, double twig3) {
  return {{0, -1, {0, 0, 0}, stem},
          {1, 0, {0, 0, 1}, stem},
          {2, 1, {0.6, 0, 1.8}, twig2},
          {3, 1, {-0.6, 0, 1.8}, twig3}};
}

}  // namespace

TEST_CASE("correct_radii: twigs thinner than the cloud resolves take at most the model's radius") {
  // Only the stem's top section (0.1, measured from 0.09) fits a: a = 0.1 / sqrt(3). The
  // twigs are under the resolved 0.085: the first, fitted 0.08 wide, takes the model's
  // a sqrt(1) = 0.0577; the second, fitted 0.03, keeps it (the model does not thicken).
  std::vector<SkeletonNode> s = fork(0.1, 0.08, 0.03);
  const lsys::extract::Taper t = lsys::extract::correct_radii(s, 0.09, 0.085);
  REQUIRE(t.fitted);
  CHECK(t.fitted_nodes == 1);
  CHECK(t.a == doctest::Approx(0.1 / std::sqrt(3.0)));
  CHECK(s[0].radius == doctest::Approx(0.1));
  CHECK(s[1].radius == doctest::Approx(0.1));
  CHECK(s[2].radius == doctest::Approx(0.1 / std::sqrt(3.0)));
  CHECK(s[3].radius == doctest::Approx(0.03));
  CHECK(t.bounded == 1);
}

TEST_CASE("correct_radii: a resolved twig keeps its radius, but none is thicker than its parent") {
  // resolved 0.05: the 0.08 twig is resolved and keeps its width; a 0.12 twig on the 0.1
  // stem is bounded by its parent.
  std::vector<SkeletonNode> s = fork(0.1, 0.08, 0.12);
  lsys::extract::correct_radii(s, 0.09, 0.05);
  CHECK(s[2].radius == doctest::Approx(0.08));
  CHECK(s[3].radius == doctest::Approx(0.1));
}

TEST_CASE("correct_radii: a tree with no section measured well enough keeps its radii") {
  std::vector<SkeletonNode> s = fork(0.01, 0.008, 0.003);
  const lsys::extract::Taper t = lsys::extract::correct_radii(s, 0.09, 0.06);
  CHECK(!t.fitted);
  CHECK(s[2].radius == doctest::Approx(0.008));
  CHECK(s[3].radius == doctest::Approx(0.003));
}
