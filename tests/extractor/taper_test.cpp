// correct_radii: the tree's own model r = a L^b, worked out by hand on a stem and two twigs
// (too few lengths to fit b: the pipe model's 1/2) and on a binary tree whose measured radii
// follow a known power of the length they carry.
#include <doctest/doctest.h>

#include <cmath>
#include <cstddef>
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

// A binary tree of unit edges `depth` levels deep: the stem, then each node's two children
// (parents first). Its radii follow r = a L^b, L the length a node carries (a node at
// level d, from 1 at the stem, carries 2^(depth + 1 - d) - 1), but the tips are fitted
// `tip_factor` times too wide.
std::vector<SkeletonNode> binary_tree(int depth, double a, double b, double tip_factor) {
  std::vector<SkeletonNode> s{{0, -1, {0, 0, 0}, 0}};
  std::vector<int> level{0};
  for (std::size_t i = 0; i < s.size(); ++i) {
    const int d = level[i] + 1;
    if (d > depth) continue;
    for (int k = 0; k < (i == 0 ? 1 : 2); ++k) {
      const auto id = static_cast<std::ptrdiff_t>(s.size());
      const Eigen::Vector3d step =
          i == 0 ? Eigen::Vector3d(0, 0, 1) : Eigen::Vector3d(k ? 0.6 : -0.6, 0, 0.8);
      const double carried = std::pow(2.0, depth + 1 - d) - 1;
      const double r = a * std::pow(carried, b) * (d == depth ? tip_factor : 1);
      s.push_back({id, static_cast<std::ptrdiff_t>(i), s[i].position + step, r});
      level.push_back(d);
    }
  }
  s[0].radius = s[1].radius;
  return s;
}

}  // namespace

TEST_CASE("correct_radii: the exponent is the tree's own, fitted to its measured sections") {
  // Depth 6, r = 0.01 L^0.35: the tips carry 1 (the model's 0.01) but are fitted 0.0115; the
  // nodes above them carry 3 or more (0.0147 and up) and are measured from 0.012. Resolved
  // 0.0145: every tip takes the model's radius; the other nodes keep theirs.
  std::vector<SkeletonNode> s = binary_tree(6, 0.01, 0.35, 1.15);
  const lsys::extract::Taper t = lsys::extract::correct_radii(s, 0.012, 0.0145);
  REQUIRE(t.fitted);
  CHECK(t.fitted_nodes == 31);
  CHECK(t.exponent == doctest::Approx(0.35));
  CHECK(t.a == doctest::Approx(0.01));
  CHECK(t.bounded == 32);
  const std::vector<SkeletonNode> truth = binary_tree(6, 0.01, 0.35, 1);
  for (std::size_t i = 0; i < s.size(); ++i) CHECK(s[i].radius == doctest::Approx(truth[i].radius));
}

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
