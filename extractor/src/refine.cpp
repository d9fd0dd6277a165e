// Skeleton refinement (see refine.hpp).
#include "refine.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>

#include <Eigen/Dense>

#include "grid.hpp"
#include "section.hpp"

namespace lsys::extract {
namespace {

using Vec = Eigen::Vector3d;

// Keeps the nodes not removed, renumbered in order; a kept node's parent is its nearest kept
// ancestor.
void compact(std::vector<SkeletonNode>& s, const std::vector<char>& removed) {
  std::vector<std::ptrdiff_t> index(s.size(), -1);
  std::vector<SkeletonNode> out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (removed[i]) continue;
    std::ptrdiff_t p = s[i].parent;
    while (p >= 0 && removed[static_cast<std::size_t>(p)]) p = s[static_cast<std::size_t>(p)].parent;
    index[i] = static_cast<std::ptrdiff_t>(out.size());
    out.push_back(s[i]);
    out.back().parent = p < 0 ? -1 : index[static_cast<std::size_t>(p)];
  }
  s = std::move(out);
}

std::size_t parent_of(const std::vector<SkeletonNode>& s, std::size_t i) {
  return static_cast<std::size_t>(s[i].parent);
}

// The unit direction of a line fitted (principal axis) through the points, oriented from
// the first to the last.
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

// The median of each node's radius and its neighbours' along its chain, `kMedianReach` each
// way, leaving out radii of 0 (sections too small to measure: a single point); 0 when all are.
constexpr int kMedianReach = 3;
std::vector<double> chain_medians(const std::vector<SkeletonNode>& s,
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

// The distance from p to the segment ab.
double segment_distance(const Vec& p, const Vec& a, const Vec& b) {
  const Vec ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - a - t * ab).norm();
}

// The ends of edge i: from node i's parent to i.
std::pair<Vec, Vec> edge_ends(const std::vector<SkeletonNode>& s, std::size_t i) {
  return {s[parent_of(s, i)].position, s[i].position};
}

// The largest radius of node i's ten nearest ancestors (0 for the root).
constexpr std::size_t kCapReach = 10;
double largest_ancestor(const std::vector<SkeletonNode>& s, std::size_t i) {
  double largest = 0;
  for (std::size_t a = i, k = 0; k < kCapReach && s[a].parent >= 0; ++k) {
    a = parent_of(s, a);
    largest = std::max(largest, s[a].radius);
  }
  return largest;
}

constexpr std::uint32_t kNoEdge = std::numeric_limits<std::uint32_t>::max();

// Skeleton edges (edge i: from node i's parent to i) in the cells of a uniform grid that
// their boxes, grown by their reach, overlap; cells as large as the largest reach, so that a
// point's own cell lists every edge that reaches it.
class EdgeCells {
 public:
  template <class Reach>
  EdgeCells(const std::vector<SkeletonNode>& s, const std::vector<std::size_t>& edges,
            Reach&& reach)
      : s_(s), reach_(s.size(), 0) {
    lo_ = Vec::Constant(std::numeric_limits<double>::infinity());
    for (const std::size_t i : edges) {
      reach_[i] = reach(i);
      cell_ = std::max(cell_, reach_[i]);
      const auto [a, b] = edge_ends(s, i);
      lo_ = lo_.cwiseMin(a.cwiseMin(b) - Vec::Constant(reach_[i]));
    }
    for (const std::size_t i : edges) {
      const auto [a, b] = edge_ends(s, i);
      const Vec grow = Vec::Constant(reach_[i]);
      const Eigen::Vector3i from = coords(a.cwiseMin(b) - grow), to = coords(a.cwiseMax(b) + grow);
      if ((to.array() >= (1 << Grid::kBits)).any())
        throw core::CloudError("the skeleton is too large for a grid of " + std::to_string(cell_));
      for (int x = from.x(); x <= to.x(); ++x)
        for (int y = from.y(); y <= to.y(); ++y)
          for (int z = from.z(); z <= to.z(); ++z)
            cells_[Grid::key({x, y, z})].push_back(static_cast<std::uint32_t>(i));
    }
  }

  // The edge nearest p among those that reach it (kNoEdge when none), and its distance.
  std::pair<std::uint32_t, double> nearest(const Vec& p) const {
    std::pair<std::uint32_t, double> best{kNoEdge, std::numeric_limits<double>::infinity()};
    if (cells_.empty()) return best;
    const Eigen::Vector3i c = coords(p);
    if ((c.array() < 0).any() || (c.array() >= (1 << Grid::kBits)).any()) return best;
    const auto it = cells_.find(Grid::key(c));
    if (it == cells_.end()) return best;
    for (const std::uint32_t i : it->second) {
      const auto [a, b] = edge_ends(s_, i);
      const double d = segment_distance(p, a, b);
      if (d < reach_[i] && d < best.second) best = {i, d};
    }
    return best;
  }

 private:
  Eigen::Vector3i coords(const Vec& p) const {
    return ((p - lo_) / cell_).array().floor().cast<int>();
  }

  const std::vector<SkeletonNode>& s_;
  std::vector<double> reach_;
  double cell_ = 0;
  Vec lo_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

}  // namespace

std::vector<std::vector<std::size_t>> child_lists(const std::vector<SkeletonNode>& s) {
  std::vector<std::vector<std::size_t>> c(s.size());
  for (std::size_t i = 1; i < s.size(); ++i)
    if (s[i].parent >= 0) c[parent_of(s, i)].push_back(i);
  return c;
}

std::size_t prune_twigs(std::vector<SkeletonNode>& s, double min_length) {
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
      compact(s, removed);
    }
  }
  return pruned;
}

void place_forks(std::vector<SkeletonNode>& s, std::size_t span, double max_shift) {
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
    if (up.size() < 3) continue;
    Eigen::Matrix3d A = Eigen::Matrix3d::Identity() * 1e-3;
    Eigen::Vector3d b = s[f].position * 1e-3;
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
    if (parent_pts.size() < 2) continue;
    const Vec parent_dir = add_line(parent_pts);
    std::size_t lines = 0;
    for (std::size_t c : children[f]) {
      std::vector<Vec> pts;
      for (std::size_t i = c; pts.size() < span; i = children[i].front()) {
        pts.push_back(s[i].position);
        if (children[i].size() != 1) break;
      }
      if (pts.size() < 2) continue;
      add_line(pts);
      ++lines;
    }
    if (lines == 0) continue;
    Vec x = A.ldlt().solve(b);
    if (!x.allFinite()) continue;
    const double reach = max_shift + 2 * s[f].radius;
    if ((x - s[f].position).norm() > reach)
      x = s[f].position + (x - s[f].position).normalized() * reach;
    s[f].position = x;
    for (std::size_t k = 1; k + 1 < up.size(); ++k)
      if ((s[up[k]].position - x).dot(parent_dir) > 0) removed[up[k]] = 1;
  }
  compact(s, removed);
}

void straighten_tips(std::vector<SkeletonNode>& s, std::size_t span) {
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
           (s[chain[end]].position - s[tip].position).norm() < 2 * s[chain[end]].radius)
      ++end;
    if (end < 2 || end + 2 > chain.size()) continue;  // a thin branch's tip: one section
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

void smooth(std::vector<SkeletonNode>& s, int iterations, double measured) {
  const auto children = child_lists(s);
  auto interior = [&](std::size_t i) { return i > 0 && children[i].size() == 1; };
  for (int it = 0; it < iterations; ++it) {
    std::vector<Vec> next(s.size());
    for (std::size_t i = 0; i < s.size(); ++i)
      next[i] = interior(i) ? (s[parent_of(s, i)].position + 2 * s[i].position +
                               s[children[i].front()].position) / 4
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

void refit_stretches(std::vector<SkeletonNode>& s, const std::vector<Eigen::Vector3f>& cloud,
                     const std::vector<std::uint32_t>& points, const StretchFit& o,
                     unsigned threads) {
  const std::size_t n = s.size();
  if (n < 2) return;
  const auto children = child_lists(s);
  const auto thin = [&](std::size_t i) { return s[i].radius < o.measured; };

  // Each point belongs to the nearest edge whose axis it lies near: within three radii of a
  // thin one (at least 1.5 spacings), within 1.5 radii plus 2 spacings of a thick one. Thin
  // and thick edges are kept in grids of their own: a thick stem grown by its reach would
  // fill as many cells as its volume holds at the twig scale.
  std::vector<std::size_t> thin_edges, thick_edges;
  for (std::size_t i = 1; i < n; ++i)
    if (s[i].radius > 0) (thin(i) ? thin_edges : thick_edges).push_back(i);
  const EdgeCells thin_cells(
      s, thin_edges, [&](std::size_t i) { return std::max(3 * s[i].radius, 1.5 * o.spacing); });
  const EdgeCells thick_cells(s, thick_edges,
                              [&](std::size_t i) { return 1.5 * s[i].radius + 2 * o.spacing; });
  std::vector<std::uint32_t> owner(points.size(), kNoEdge);
  core::parallel_chunks(points.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const Vec p = cloud[points[k]].cast<double>();
      const auto a = thin_cells.nearest(p), b = thick_cells.nearest(p);
      owner[k] = a.second <= b.second ? a.first : b.first;
    }
  });
  std::vector<std::size_t> first(n + 1, 0);
  for (const std::uint32_t i : owner)
    if (i != kNoEdge) ++first[i + 1];
  std::partial_sum(first.begin(), first.end(), first.begin());
  std::vector<Vec> owned(first[n]);
  std::vector<std::size_t> next(first.begin(), first.end() - 1);
  for (std::size_t k = 0; k < points.size(); ++k)
    if (owner[k] != kNoEdge) owned[next[owner[k]]++] = cloud[points[k]].cast<double>();

  // Each node: one cylinder through the points of the straight stretch around it.
  auto direction = [&](std::size_t i) -> Vec {
    const auto [a, b] = edge_ends(s, i);
    const Vec d = b - a;
    return d.norm() > 0 ? Vec(d / d.norm()) : Vec::Zero();
  };
  const double straight = std::cos(o.turn);
  std::vector<double> radius(n, 0);
  std::vector<Vec> position(n, Vec::Constant(std::numeric_limits<double>::quiet_NaN()));
  core::parallel_chunks(n, threads, [&](std::size_t begin, std::size_t end) {
    std::vector<std::size_t> stretch;
    std::vector<Vec> pts, nodes;
    std::vector<double> off;
    for (std::size_t i = std::max<std::size_t>(begin, 1); i < end; ++i) {
      if (!(s[i].radius > 0)) continue;
      stretch.assign(1, i);
      Vec d = direction(i);
      double along = 0;
      for (std::size_t a = i; s[a].parent > 0 && along < o.window / 2;) {
        const std::size_t p = parent_of(s, a);
        if (direction(p).dot(d) < straight) break;
        along += (s[a].position - s[p].position).norm();
        stretch.push_back(p), d = direction(p), a = p;
      }
      d = direction(i), along = 0;
      for (std::size_t a = i; !children[a].empty() && along < o.window / 2;) {
        const std::size_t c = *std::max_element(children[a].begin(), children[a].end(),
                                                [&](std::size_t x, std::size_t y) {
                                                  return direction(x).dot(d) < direction(y).dot(d);
                                                });
        if (direction(c).dot(d) < straight) break;
        along += (s[c].position - s[a].position).norm();
        stretch.push_back(c), d = direction(c), a = c;
      }
      pts.clear(), nodes.clear();
      for (const std::size_t k : stretch) {
        pts.insert(pts.end(), owned.begin() + static_cast<std::ptrdiff_t>(first[k]),
                   owned.begin() + static_cast<std::ptrdiff_t>(first[k + 1]));
        const auto [a, b] = edge_ends(s, k);
        nodes.push_back(a), nodes.push_back(b);
      }
      if (pts.size() < (thin(i) ? o.min_points : 2 * o.min_points)) continue;
      Vec mean;
      const Vec axis = line_direction(nodes, mean);
      if (!thin(i)) {
        // A thick branch's sections sit off its axis where they hold part of its ring (one
        // side shaded, or arms meeting at a fork): the node moves onto the cylinder's axis.
        Cylinder c{mean, axis, s[i].radius};
        if (!refine_cylinder(pts, c, o.spacing / 2, 12) || c.radius < s[i].radius / 2 ||
            c.radius > 2 * s[i].radius)
          continue;
        const Vec onto = c.foot(s[i].position);
        if ((onto - s[i].position).norm() <= s[i].radius) position[i] = onto;
        continue;
      }
      Vec centroid = Vec::Zero();
      for (const Vec& p : pts) centroid += p;
      Cylinder c{centroid / static_cast<double>(pts.size()), axis, s[i].radius};
      if (!refine_cylinder(pts, c, o.spacing / 2, 12)) continue;
      // Range noise scatters the points about the surface, and their mean distance from the
      // axis grows by about the scatter's square over the diameter: the radius is taken back
      // by the points' robust scatter (1.4826 median absolute deviations).
      off.clear();
      for (const Vec& p : pts) off.push_back(c.distance(p) - c.radius);
      const double mid = median(off);
      for (double& f : off) f = std::abs(f - mid);
      const double scatter = 1.4826 * median(off);
      const double r =
          std::sqrt(std::max(c.radius * c.radius - scatter * scatter, c.radius * c.radius / 4));
      if (r > 0.4 * s[i].radius && r < 2.5 * s[i].radius) radius[i] = r;
    }
  });
  for (std::size_t i = 1; i < n; ++i) {
    if (radius[i] > 0) s[i].radius = radius[i];
    if (position[i].allFinite()) s[i].position = position[i];
  }
  // Running medians along the chains, each node no thicker than the largest of its ten
  // nearest ancestors (already capped).
  const std::vector<double> medians = chain_medians(s, children);
  s[0].radius = medians[0];
  for (std::size_t i = 1; i < n; ++i) s[i].radius = std::min(medians[i], largest_ancestor(s, i));
}

}  // namespace lsys::extract
