// Refitting each node of a fine skeleton to the points of the straight stretch of branch
// around it (see refit_stretches in refine.hpp).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>

#include <Eigen/Core>

#include "chains.hpp"
#include "grid.hpp"
#include "refine.hpp"
#include "section.hpp"

namespace lsys::extract {
namespace {

using Vec = Eigen::Vector3d;

// A point lies near a thin edge within 3 radii (at least 1.5 spacings: a twig's radius is
// near the scan's noise), near a thick one within 1.5 radii plus 2 spacings (a stem's points
// scatter by the noise about its surface, not by its radius).
constexpr double kThinReachRadii = 3;
constexpr double kThinReachSpacings = 1.5;
constexpr double kThickReachRadii = 1.5;
constexpr double kThickReachSpacings = 2;
// A thick node's cylinder needs twice a thin one's points: it moves the node, not only its
// radius.
constexpr std::size_t kThickPointsFactor = 2;
// The cylinder's robust fit: soft-L1 weights at half a spacing (the scan's noise), 12
// Gauss-Newton steps (it starts from the stretch's own line and settles in a few).
constexpr double kSoftL1Spacings = 0.5;
constexpr int kCylinderSteps = 12;
// A thick node moves onto a cylinder within a factor 2 of its radius (else the cylinder fits
// something else: a neighbour, a fork's arms).
constexpr double kThickRadiusFactor = 2;
// The scatter takes back at most half the radius; a thin node takes the result when it is
// 0.4 to 2.5 times its radius (beyond that, the stretch holds clutter or too little).
constexpr double kMaxShrink = 2;
constexpr double kThinMin = 0.4;
constexpr double kThinMax = 2.5;
// A tip goes out to the 95th percentile of its points beyond it (range noise scatters the
// farthest few past the end), when 3 or more lie beyond.
constexpr double kTipQuantile = 0.95;
constexpr std::size_t kMinTipPoints = 3;

// The distance from p to the segment ab.
double segment_distance(const Vec& p, const Vec& a, const Vec& b) {
  const Vec ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0 ? std::clamp((p - a).dot(ab) / l2, 0.0, 1.0) : 0.0;
  return (p - a - t * ab).norm();
}

// The ends of edge i: from node i's parent to i.
std::pair<Vec, Vec> edge_ends(const std::vector<core::SkeletonNode>& s, std::size_t i) {
  return {s[parent_of(s, i)].position, s[i].position};
}

constexpr std::uint32_t kNoEdge = std::numeric_limits<std::uint32_t>::max();

// Skeleton edges (edge i: from node i's parent to i) in the cells of a uniform grid that
// their boxes, grown by their reach, overlap; cells as large as the largest reach, so that a
// point's own cell lists every edge that reaches it.
class EdgeCells {
 public:
  template <class Reach>
  EdgeCells(const std::vector<core::SkeletonNode>& s, const std::vector<std::size_t>& edges,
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

  const std::vector<core::SkeletonNode>& s_;
  std::vector<double> reach_;
  double cell_ = 0;
  Vec lo_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

// The unit direction of edge i (zero when its ends coincide).
Vec edge_direction(const std::vector<core::SkeletonNode>& s, std::size_t i) {
  const auto [a, b] = edge_ends(s, i);
  const Vec d = b - a;
  return d.norm() > 0 ? Vec(d / d.norm()) : Vec::Zero();
}

// The points of `cloud` listed in `points` by the edge they belong to (see refit_stretches):
// those of edge i are owned[first[i] .. first[i + 1]]. Thin and thick edges are kept in grids
// of their own: a thick stem grown by its reach would fill as many cells as its volume holds
// at the twig scale.
struct EdgePoints {
  std::vector<std::size_t> first;
  std::vector<Vec> owned;
};

EdgePoints edge_points(const std::vector<core::SkeletonNode>& s,
                       const std::vector<Eigen::Vector3f>& cloud,
                       const std::vector<std::uint32_t>& points, const StretchFit& o,
                       unsigned threads) {
  const std::size_t n = s.size();
  std::vector<std::size_t> thin_edges, thick_edges;
  for (std::size_t i = 1; i < n; ++i)
    if (s[i].radius > 0) (s[i].radius < o.measured ? thin_edges : thick_edges).push_back(i);
  const EdgeCells thin_cells(s, thin_edges, [&](std::size_t i) {
    return std::max(kThinReachRadii * s[i].radius, kThinReachSpacings * o.spacing);
  });
  const EdgeCells thick_cells(s, thick_edges, [&](std::size_t i) {
    return kThickReachRadii * s[i].radius + kThickReachSpacings * o.spacing;
  });
  std::vector<std::uint32_t> owner(points.size(), kNoEdge);
  core::parallel_chunks(points.size(), threads, [&](std::size_t begin, std::size_t end) {
    for (std::size_t k = begin; k < end; ++k) {
      const Vec p = cloud[points[k]].cast<double>();
      const auto a = thin_cells.nearest(p), b = thick_cells.nearest(p);
      owner[k] = a.second <= b.second ? a.first : b.first;
    }
  });
  EdgePoints e;
  e.first.assign(n + 1, 0);
  for (const std::uint32_t i : owner)
    if (i != kNoEdge) ++e.first[i + 1];
  std::partial_sum(e.first.begin(), e.first.end(), e.first.begin());
  e.owned.resize(e.first[n]);
  std::vector<std::size_t> next(e.first.begin(), e.first.end() - 1);
  for (std::size_t k = 0; k < points.size(); ++k)
    if (owner[k] != kNoEdge) e.owned[next[owner[k]]++] = cloud[points[k]].cast<double>();
  return e;
}

// The straight stretch around node i into `stretch`: i, then its ancestors up to half
// `window` while the chain turns less than `straight` (a cosine), then its children the same
// way, each time the one that turns least.
void stretch_around(const std::vector<core::SkeletonNode>& s,
                    const std::vector<std::vector<std::size_t>>& children, std::size_t i,
                    double window, double straight, std::vector<std::size_t>& stretch) {
  stretch.assign(1, i);
  Vec d = edge_direction(s, i);
  double along = 0;
  for (std::size_t a = i; s[a].parent > 0 && along < window / 2;) {
    const std::size_t p = parent_of(s, a);
    if (edge_direction(s, p).dot(d) < straight) break;
    along += (s[a].position - s[p].position).norm();
    stretch.push_back(p), d = edge_direction(s, p), a = p;
  }
  d = edge_direction(s, i), along = 0;
  for (std::size_t a = i; !children[a].empty() && along < window / 2;) {
    const std::size_t c = *std::max_element(
        children[a].begin(), children[a].end(), [&](std::size_t x, std::size_t y) {
          return edge_direction(s, x).dot(d) < edge_direction(s, y).dot(d);
        });
    if (edge_direction(s, c).dot(d) < straight) break;
    along += (s[c].position - s[a].position).norm();
    stretch.push_back(c), d = edge_direction(s, c), a = c;
  }
}

// The robust scatter (1.4826 median absolute deviations) of the points' distances from the
// cylinder's surface, reordering `off`.
double scatter_about(const std::vector<Vec>& pts, const Cylinder& c, std::vector<double>& off) {
  off.clear();
  for (const Vec& p : pts) off.push_back(c.distance(p) - c.radius);
  const double mid = median(off);
  for (double& f : off) f = std::abs(f - mid);
  return kMadToDeviation * median(off);
}

// A thick branch's sections sit off its axis where they hold part of its ring (one side
// shaded, or arms meeting at a fork): node `at` moves onto the cylinder's axis (`onto`, NaN
// when it stays), and the points' scatter about the cylinder is the scan's noise there
// (`scatter`, NaN when the cylinder fits something else).
struct OntoAxis {
  Vec onto = Vec::Constant(std::numeric_limits<double>::quiet_NaN());
  double scatter = std::numeric_limits<double>::quiet_NaN();
};
OntoAxis onto_axis(const std::vector<Vec>& pts, const Vec& mean, const Vec& axis,
                   const core::SkeletonNode& at, double spacing, std::vector<double>& off) {
  OntoAxis out;
  Cylinder c{mean, axis, at.radius};
  if (!refine_cylinder(pts, c, kSoftL1Spacings * spacing, kCylinderSteps) ||
      c.radius < at.radius / kThickRadiusFactor || c.radius > kThickRadiusFactor * at.radius)
    return out;
  out.scatter = scatter_about(pts, c, off);
  const Vec onto = c.foot(at.position);
  if ((onto - at.position).norm() <= at.radius) out.onto = onto;
  return out;
}

// A thin node's radius from the cylinder through the stretch's points, 0 when it keeps its
// own. Range noise scatters the points about the surface, and their mean distance from the
// axis grows by about the scatter's square over the diameter: the radius is taken back by
// the points' robust scatter (1.4826 median absolute deviations).
double thin_radius(const std::vector<Vec>& pts, const Vec& axis, const core::SkeletonNode& at,
                   double spacing, std::vector<double>& off) {
  Vec centroid = Vec::Zero();
  for (const Vec& p : pts) centroid += p;
  Cylinder c{centroid / static_cast<double>(pts.size()), axis, at.radius};
  if (!refine_cylinder(pts, c, kSoftL1Spacings * spacing, kCylinderSteps)) return 0;
  const double scatter = scatter_about(pts, c, off);
  const double r = std::sqrt(std::max(c.radius * c.radius - scatter * scatter,
                                      c.radius * c.radius / (kMaxShrink * kMaxShrink)));
  return r > kThinMin * at.radius && r < kThinMax * at.radius ? r : 0;
}

// A tip's section is the barycenter of its branch's last layer, inside it by up to half a
// layer: each tip moves out along its edge to where its points end.
void extend_tips(std::vector<core::SkeletonNode>& s,
                 const std::vector<std::vector<std::size_t>>& children, const EdgePoints& e) {
  std::vector<double> beyond;
  for (std::size_t i = 1; i < s.size(); ++i) {
    if (!children[i].empty()) continue;
    const Vec d = edge_direction(s, i);
    beyond.clear();
    for (std::size_t k = e.first[i]; k < e.first[i + 1]; ++k) {
      const double u = (e.owned[k] - s[i].position).dot(d);
      if (u > 0) beyond.push_back(u);
    }
    if (beyond.size() < kMinTipPoints) continue;
    const auto at = beyond.begin() + static_cast<std::ptrdiff_t>(
                                         kTipQuantile * static_cast<double>(beyond.size() - 1));
    std::nth_element(beyond.begin(), at, beyond.end());
    s[i].position += d * *at;
  }
}

}  // namespace

double refit_stretches(std::vector<core::SkeletonNode>& s,
                       const std::vector<Eigen::Vector3f>& cloud,
                       const std::vector<std::uint32_t>& points, const StretchFit& o,
                       unsigned threads) {
  const std::size_t n = s.size();
  if (n < 2) return 0;
  const auto children = child_lists(s);
  const auto thin = [&](std::size_t i) { return s[i].radius < o.measured; };
  const EdgePoints e = edge_points(s, cloud, points, o, threads);
  const double straight = std::cos(o.turn);
  std::vector<double> radius(n, 0);
  std::vector<OntoAxis> thick(n);
  core::parallel_chunks(n, threads, [&](std::size_t begin, std::size_t end) {
    std::vector<std::size_t> stretch;
    std::vector<Vec> pts, nodes;
    std::vector<double> off;
    for (std::size_t i = std::max<std::size_t>(begin, 1); i < end; ++i) {
      if (!(s[i].radius > 0)) continue;
      stretch_around(s, children, i, o.window, straight, stretch);
      pts.clear(), nodes.clear();
      for (const std::size_t k : stretch) {
        pts.insert(pts.end(), e.owned.begin() + static_cast<std::ptrdiff_t>(e.first[k]),
                   e.owned.begin() + static_cast<std::ptrdiff_t>(e.first[k + 1]));
        const auto [a, b] = edge_ends(s, k);
        nodes.push_back(a), nodes.push_back(b);
      }
      if (pts.size() < (thin(i) ? o.min_points : kThickPointsFactor * o.min_points)) continue;
      Vec mean;
      const Vec axis = line_direction(nodes, mean);
      if (thin(i))
        radius[i] = thin_radius(pts, axis, s[i], o.spacing, off);
      else
        thick[i] = onto_axis(pts, mean, axis, s[i], o.spacing, off);
    }
  });
  std::vector<double> scatter;
  for (std::size_t i = 1; i < n; ++i) {
    if (radius[i] > 0) s[i].radius = radius[i];
    if (thick[i].onto.allFinite()) s[i].position = thick[i].onto;
    if (std::isfinite(thick[i].scatter)) scatter.push_back(thick[i].scatter);
  }
  extend_tips(s, children, e);
  // Running medians along the chains, each node no thicker than the largest of its ten
  // nearest ancestors (already capped).
  const std::vector<double> medians = chain_medians(s, children);
  s[0].radius = medians[0];
  for (std::size_t i = 1; i < n; ++i) s[i].radius = std::min(medians[i], largest_ancestor(s, i));
  return scatter.empty() ? 0 : median(scatter);
}

}  // namespace lsys::extract
