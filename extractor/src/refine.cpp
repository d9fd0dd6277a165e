// Skeleton refinement (see refine.hpp).
#include "refine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

#include <Eigen/Dense>

#include "chains.hpp"
#include "section.hpp"
#include "stages.hpp"

namespace lsys::extract {
namespace {

using Vec = Eigen::Vector3d;

// A line is fitted through two points or more.
constexpr std::size_t kLinePoints = 2;
// A fork's parent chain: the fork (left out of the line: it mixes the arms) and a line's
// points.
constexpr std::size_t kMinParentChain = kLinePoints + 1;
// The fork's least-squares point is pulled toward where it was with this weight (against 1
// a line), so that parallel lines leave it in place.
constexpr double kForkAnchor = 1e-3;
// A fork moves at most 2 of its radii beyond the shift allowed: the arms' lines meet inside
// a thick fork.
constexpr double kForkReachRadii = 2;
// A tip's ring: the nodes within 2 radii of the tip (the branch's end cut by no layer).
constexpr double kTipRingRadii = 2;

// Keeps the nodes not removed, renumbered in order; a kept node's parent is its nearest kept
// ancestor. `carried` (one value a node) keeps the values of the nodes kept.
void compact(std::vector<core::SkeletonNode>& s, const std::vector<char>& removed,
             std::vector<double>* carried = nullptr) {
  std::vector<std::ptrdiff_t> index(s.size(), -1);
  std::vector<core::SkeletonNode> out;
  std::size_t kept = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (removed[i]) continue;
    if (carried) (*carried)[kept++] = (*carried)[i];
    std::ptrdiff_t p = s[i].parent;
    while (p >= 0 && removed[static_cast<std::size_t>(p)])
      p = s[static_cast<std::size_t>(p)].parent;
    index[i] = static_cast<std::ptrdiff_t>(out.size());
    out.push_back(s[i]);
    out.back().id = index[i];
    out.back().parent = p < 0 ? -1 : index[static_cast<std::size_t>(p)];
  }
  if (carried) carried->resize(kept);
  s = std::move(out);
}

}  // namespace

std::size_t parent_of(const std::vector<core::SkeletonNode>& s, std::size_t i) {
  return static_cast<std::size_t>(s[i].parent);
}

Vec line_direction(const std::vector<Vec>& pts, Vec& mean) {
  mean = Vec::Zero();
  for (const Vec& p : pts) mean += p;
  mean /= static_cast<double>(pts.size());
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const Vec& p : pts) cov += (p - mean) * (p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov);
  Vec d = eig.eigenvectors().col(2);
  if (d.dot(pts.back() - pts.front()) < 0) d = -d;
  return d;
}

// The running medians' reach each way along a chain: over seven sections, a few fitted wide
// or narrow by leaves or shade do not move them.
constexpr int kMedianReach = 3;

std::vector<double> chain_medians(const std::vector<core::SkeletonNode>& s,
                                  const std::vector<std::vector<std::size_t>>& children) {
  std::vector<double> radius(s.size());
  std::vector<double> window;
  for (std::size_t i = 0; i < s.size(); ++i) {
    window.clear();
    auto add = [&](std::size_t k) {
      if (s[k].radius > 0) window.push_back(s[k].radius);
    };
    add(i);
    std::size_t a = i, b = i;
    for (int k = 0; k < kMedianReach; ++k) {
      if (s[a].parent >= 0 && children[parent_of(s, a)].size() == 1) {
        a = parent_of(s, a);
        add(a);
      }
      if (children[b].size() == 1) {
        b = children[b].front();
        add(b);
      }
    }
    radius[i] = window.empty() ? 0 : median(window);
  }
  return radius;
}

// A radius cap from the ten nearest ancestors: a branch's base, past the fork's own
// sections, which may be fitted small.
constexpr std::size_t kCapReach = 10;

double largest_ancestor(const std::vector<core::SkeletonNode>& s, std::size_t i) {
  double largest = 0;
  for (std::size_t a = i, k = 0; k < kCapReach && s[a].parent >= 0; ++k) {
    a = parent_of(s, a);
    largest = std::max(largest, s[a].radius);
  }
  return largest;
}

std::vector<std::vector<std::size_t>> child_lists(const std::vector<core::SkeletonNode>& s) {
  std::vector<std::vector<std::size_t>> c(s.size());
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s[i].parent >= 0) c[parent_of(s, i)].push_back(i);
  return c;
}

std::size_t prune_twigs(std::vector<core::SkeletonNode>& s, double min_length,
                        std::vector<double>* carried) {
  std::size_t pruned = 0;
  for (bool again = true; again;) {
    again = false;
    const auto children = child_lists(s);
    std::vector<char> removed(s.size(), 0);
    for (std::size_t tip = 1; tip < s.size(); ++tip) {
      if (!children[tip].empty()) continue;
      std::vector<std::size_t> chain{tip};
      double length = 0;
      std::size_t i = tip;
      while (s[i].parent >= 0 && children[parent_of(s, i)].size() == 1) {
        length += (s[i].position - s[parent_of(s, i)].position).norm();
        i = parent_of(s, i);
        chain.push_back(i);
      }
      if (s[i].parent < 0) continue;  // the chain reaches the root: the tree's only axis
      const std::size_t fork = parent_of(s, i);
      length += (s[i].position - s[fork].position).norm();
      if (length >= min_length + s[fork].radius) continue;
      for (std::size_t k : chain) removed[k] = 1;
      ++pruned;
      again = true;
    }
    // A fork whose every child chain was removed keeps its first one.
    if (again) {
      for (std::size_t f = 0; f < s.size(); ++f) {
        if (children[f].size() < 2 || removed[f]) continue;
        if (std::none_of(children[f].begin(), children[f].end(),
                         [&](std::size_t c) { return removed[c] == 0; })) {
          --pruned;
          for (std::size_t k = children[f].front();; k = children[k].front()) {
            removed[k] = 0;
            if (children[k].empty()) break;
          }
        }
      }
      compact(s, removed, carried);
    }
  }
  return pruned;
}

void place_forks(std::vector<core::SkeletonNode>& s, std::size_t span, double max_shift) {
  const auto children = child_lists(s);
  std::vector<char> removed(s.size(), 0);
  for (std::size_t f = 1; f < s.size(); ++f) {
    if (children[f].size() < 2) continue;
    // The parent chain up to `span` nodes, nearest first, stopping at a fork or the root.
    std::vector<std::size_t> up{f};
    for (std::size_t i = f; up.size() <= span && s[i].parent >= 0;) {
      i = parent_of(s, i);
      up.push_back(i);
      if (children[i].size() != 1) break;
    }
    if (up.size() < kMinParentChain) continue;
    Eigen::Matrix3d A = Eigen::Matrix3d::Identity() * kForkAnchor;
    Eigen::Vector3d b = s[f].position * kForkAnchor;
    auto add_line = [&](const std::vector<Vec>& pts) {
      Vec mean;
      const Vec d = line_direction(pts, mean);
      const Eigen::Matrix3d P = Eigen::Matrix3d::Identity() - d * d.transpose();
      A += P;
      b += P * mean;
      return d;
    };
    std::vector<Vec> parent_pts;
    for (auto it = up.rbegin() + 0; it != up.rend(); ++it) parent_pts.push_back(s[*it].position);
    parent_pts.pop_back();  // the fork itself mixes the arms
    if (parent_pts.size() < kLinePoints) continue;
    const Vec parent_dir = add_line(parent_pts);
    std::size_t lines = 0;
    for (std::size_t c : children[f]) {
      std::vector<Vec> pts;
      for (std::size_t i = c; pts.size() < span; i = children[i].front()) {
        pts.push_back(s[i].position);
        if (children[i].size() != 1) break;
      }
      if (pts.size() < kLinePoints) continue;
      add_line(pts);
      ++lines;
    }
    if (lines == 0) continue;
    Vec x = A.ldlt().solve(b);
    if (!x.allFinite()) continue;
    const double reach = max_shift + kForkReachRadii * s[f].radius;
    if ((x - s[f].position).norm() > reach)
      x = s[f].position + (x - s[f].position).normalized() * reach;
    s[f].position = x;
    for (std::size_t k = 1; k + 1 < up.size(); ++k)
      if ((s[up[k]].position - x).dot(parent_dir) > 0) removed[up[k]] = 1;
  }
  compact(s, removed);
}

void straighten_tips(std::vector<core::SkeletonNode>& s, std::size_t span) {
  const auto children = child_lists(s);
  std::vector<std::size_t> chain;
  for (std::size_t tip = 1; tip < s.size(); ++tip) {
    if (!children[tip].empty()) continue;
    chain.assign(1, tip);
    for (std::size_t i = tip; s[i].parent >= 0 && children[parent_of(s, i)].size() == 1;) {
      i = parent_of(s, i);
      chain.push_back(i);
    }
    std::size_t end = 1;
    while (end < chain.size() &&
           (s[chain[end]].position - s[tip].position).norm() < kTipRingRadii * s[chain[end]].radius)
      ++end;
    // A thin branch's tip: one section; or too few before it for a line.
    if (end < kLinePoints || end + kLinePoints > chain.size()) continue;
    std::vector<Vec> before;
    for (std::size_t k = std::min(chain.size(), end + span); k-- > end;)
      before.push_back(s[chain[k]].position);
    Vec mean;
    const Vec d = line_direction(before, mean);
    for (std::size_t k = 0; k < end; ++k) {
      Vec& p = s[chain[k]].position;
      p = mean + d * (p - mean).dot(d);
    }
  }
}

void smooth(std::vector<core::SkeletonNode>& s, int iterations, double measured) {
  const auto children = child_lists(s);
  auto interior = [&](std::size_t i) { return i > 0 && children[i].size() == 1; };
  for (int it = 0; it < iterations; ++it) {
    std::vector<Vec> next(s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
      next[i] = interior(i) ? (s[parent_of(s, i)].position + 2 * s[i].position +
                               s[children[i].front()].position) /
                                  4
                            : s[i].position;
    for (std::size_t i = 0; i < s.size(); ++i) s[i].position = next[i];
  }
  const std::vector<double> radius = chain_medians(s, children);
  // A branch is no thicker than what carries it (leaf clutter, forks and the noise of thin
  // twigs fit wide sections): each node no thicker than the median of its three nearest
  // ancestors, already capped, so that one section fitted too small does not thin the whole
  // branch above it. A node with no measured radius near it takes that median. A radius of
  // at least `measured`, whose section holds points enough that noise does not inflate it,
  // is capped only by the largest of its ten nearest ancestors: capped by the median of
  // three, a stretch of stem shaded down to a partial arc (fitted small) would thin the whole
  // stem above it, while a leafy crown's wide sections still take their branches' radii.
  s[0].radius = radius[0];
  for (std::size_t i = 1; i < s.size(); ++i) {
    std::array<double, 3> up{};
    std::size_t n = 0;
    for (std::size_t a = i; n < up.size() && s[a].parent >= 0;) {
      a = parent_of(s, a);
      up[n++] = s[a].radius;
    }
    const double largest = largest_ancestor(s, i);
    // The median (of two, the larger).
    double cap = up[0];
    if (n == 2) cap = std::max(up[0], up[1]);
    if (n == 3) cap = std::max(std::min(up[0], up[1]), std::min(std::max(up[0], up[1]), up[2]));
    s[i].radius = radius[i] >= measured ? std::min(radius[i], largest)
                  : radius[i] > 0       ? std::min(radius[i], cap)
                                        : cap;
  }
}

// The root's axis rises at least this much (its z per unit length, about 17 degrees from the
// horizontal) for the root to go down it: a flatter one would take the root far aside.
constexpr double kMinRootRise = 0.3;
// A twig shorter than 0.8 layers is a cross-section of noise beside its branch.
constexpr double kMinTwigLayers = 0.8;
// Forks: placed on the lines through 4 nodes of each chain (a straight stretch), at most 2
// layers away (a fork's arms merged over a layer or two below it).
constexpr std::size_t kForkSpan = 4;
constexpr double kForkShiftLayers = 2;
// Smoothing: three binomial passes.
constexpr int kSmoothIterations = 3;
// Tips straightened along the line through the 4 nodes before them.
constexpr std::size_t kTipSpan = 4;
// Stretches refitted over 2.5 layers (a few sections either side of a node).
constexpr double kStretchLayers = 2.5;

Refined refine_skeleton(std::vector<core::SkeletonNode>& s, std::vector<double> area_ratio,
                        const Plane& ground, double zmin, const Scales& scales,
                        const core::PointCloud& cloud, const std::vector<std::uint32_t>& kept,
                        unsigned threads) {
  // The root goes down its axis to the lowest point of the stem.
  if (s.size() > 1) {
    const auto kids = child_lists(s);
    const Vec a = (s[kids[0].empty() ? 0 : kids[0].front()].position - s[0].position).normalized();
    if (a.z() > kMinRootRise) s[0].position -= a * ((above(ground, s[0].position) - zmin) / a.z());
  }
  Refined out;
  out.pruned = prune_twigs(s, kMinTwigLayers * scales.interval, &area_ratio);
  for (std::size_t i = 0; i < s.size(); ++i) s[i].radius *= area_ratio[i];
  place_forks(s, kForkSpan, kForkShiftLayers * scales.interval);
  smooth(s, kSmoothIterations, kMeasuredSpacings * scales.spacing);
  straighten_tips(s, kTipSpan);
  out.scatter = refit_stretches(
      s, cloud.points, kept,
      {kMeasuredSpacings * scales.spacing, scales.spacing, kStretchLayers * scales.interval},
      threads);
  return out;
}

}  // namespace lsys::extract
