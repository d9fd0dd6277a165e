// Skeleton comparison. Each sample of one skeleton finds its nearest sample of the other
// with a k-d tree; every segment owning a sample within (that distance + the other's
// largest half-piece) is then measured exactly, which finds the nearest edge point: a
// segment nearer than d_nn has a sample within d_nn + half a piece of the query.
#include "lsys/skeleton/compare.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <tuple>
#include <utility>
#include <vector>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

namespace lsys::skeleton {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A static k-d tree over points: the median of each range is its node (split on the axis of
// largest extent); ranges of at most kLeaf points are scanned.
class KdTree {
 public:
  explicit KdTree(const std::vector<Eigen::Vector3d>& points)
      : points_(points), order_(points.size()), axis_(points.size(), 0) {
    std::iota(order_.begin(), order_.end(), std::size_t{0});
    build(0, order_.size());
    std::vector<Eigen::Vector3d> sorted(points_.size());
    for (std::size_t i = 0; i < order_.size(); ++i) sorted[i] = points_[order_[i]];
    points_ = std::move(sorted);
  }

  bool empty() const { return points_.empty(); }

  // The nearest point's original index and squared distance (kInf when empty).
  std::pair<std::size_t, double> nearest(const Eigen::Vector3d& q) const {
    std::pair<std::size_t, double> best{0, kInf};
    nearest(0, points_.size(), q, best);
    return {order_.empty() ? 0 : order_[best.first], best.second};
  }

  // Calls f(original index) for every point within distance r of q.
  template <class F>
  void within(const Eigen::Vector3d& q, double r, F&& f) const {
    within(0, points_.size(), q, r * r, f);
  }

 private:
  static constexpr std::size_t kLeaf = 8;

  void build(std::size_t lo, std::size_t hi) {
    if (hi - lo <= kLeaf) return;
    Eigen::Vector3d min = Eigen::Vector3d::Constant(kInf), max = -min;
    for (std::size_t i = lo; i < hi; ++i) {
      min = min.cwiseMin(points_[order_[i]]);
      max = max.cwiseMax(points_[order_[i]]);
    }
    Eigen::Index axis = 0;
    (max - min).maxCoeff(&axis);
    std::size_t mid = lo + (hi - lo) / 2;
    std::nth_element(
        order_.begin() + static_cast<std::ptrdiff_t>(lo),
        order_.begin() + static_cast<std::ptrdiff_t>(mid),
        order_.begin() + static_cast<std::ptrdiff_t>(hi),
        [&](std::size_t a, std::size_t b) { return points_[a][axis] < points_[b][axis]; });
    axis_[mid] = static_cast<unsigned char>(axis);
    build(lo, mid);
    build(mid + 1, hi);
  }

  void nearest(std::size_t lo, std::size_t hi, const Eigen::Vector3d& q,
               std::pair<std::size_t, double>& best) const {
    if (hi - lo <= kLeaf) {
      for (std::size_t i = lo; i < hi; ++i) {
        double d2 = (points_[i] - q).squaredNorm();
        if (d2 < best.second) best = {i, d2};
      }
      return;
    }
    std::size_t mid = lo + (hi - lo) / 2;
    int axis = axis_[mid];
    double d2 = (points_[mid] - q).squaredNorm();
    if (d2 < best.second) best = {mid, d2};
    double diff = q[axis] - points_[mid][axis];
    if (diff < 0) {
      nearest(lo, mid, q, best);
      if (diff * diff < best.second) nearest(mid + 1, hi, q, best);
    } else {
      nearest(mid + 1, hi, q, best);
      if (diff * diff < best.second) nearest(lo, mid, q, best);
    }
  }

  template <class F>
  void within(std::size_t lo, std::size_t hi, const Eigen::Vector3d& q, double r2, F& f) const {
    if (hi - lo <= kLeaf) {
      for (std::size_t i = lo; i < hi; ++i) {
        if ((points_[i] - q).squaredNorm() <= r2) f(order_[i]);
      }
      return;
    }
    std::size_t mid = lo + (hi - lo) / 2;
    int axis = axis_[mid];
    if ((points_[mid] - q).squaredNorm() <= r2) f(order_[mid]);
    double diff = q[axis] - points_[mid][axis];
    if (diff <= 0 || diff * diff <= r2) within(lo, mid, q, r2, f);
    if (diff >= 0 || diff * diff <= r2) within(mid + 1, hi, q, r2, f);
  }

  std::vector<Eigen::Vector3d> points_;
  std::vector<std::size_t> order_;
  std::vector<unsigned char> axis_;
};

// One skeleton prepared as the target of distance queries.
struct Target {
  const core::Skeleton& skeleton;
  core::Radii radii;
  std::vector<std::ptrdiff_t> parent;
  std::vector<Sample> samples;
  KdTree tree;
  double half_piece = 0;  // largest distance from an edge point to its nearest own sample

  static std::vector<Eigen::Vector3d> positions(const std::vector<Sample>& samples) {
    std::vector<Eigen::Vector3d> p(samples.size());
    for (std::size_t i = 0; i < samples.size(); ++i) p[i] = samples[i].position;
    return p;
  }

  Target(const core::Skeleton& s, core::Radii r, double step)
      : skeleton(s),
        radii(r),
        parent(parent_indices(s)),
        samples(resample(s, step, r)),
        tree(positions(samples)) {
    for (const Sample& x : samples) half_piece = std::max(half_piece, x.length / 2);
  }

  // Distance from q to the edge ending at node `edge` (a point for a root), and the radius
  // at the nearest point.
  std::pair<double, double> to_edge(const Eigen::Vector3d& q, std::size_t edge) const {
    const core::SkeletonNode& b = skeleton.nodes[edge];
    if (parent[edge] < 0) return {(q - b.position).norm(), b.radius};
    const core::SkeletonNode& a = skeleton.nodes[static_cast<std::size_t>(parent[edge])];
    Eigen::Vector3d ab = b.position - a.position;
    double len2 = ab.squaredNorm();
    double t = len2 > 0 ? std::clamp((q - a.position).dot(ab) / len2, 0.0, 1.0) : 0.0;
    return {(q - (a.position + t * ab)).norm(), core::edge_radius(a, b, t, radii)};
  }

  // Distance from q to the skeleton and the radius there (kInf, 0 when it has no nodes).
  std::pair<double, double> query(const Eigen::Vector3d& q) const {
    if (tree.empty()) return {kInf, 0.0};
    auto [nearest, d2] = tree.nearest(q);
    std::pair<double, double> best = to_edge(q, samples[nearest].edge);
    std::size_t last = samples[nearest].edge;
    tree.within(q, std::sqrt(d2) + half_piece, [&](std::size_t i) {
      std::size_t edge = samples[i].edge;
      if (edge == last) return;
      last = edge;
      std::pair<double, double> d = to_edge(q, edge);
      if (d.first < best.first) best = d;
    });
    return best;
  }
};

struct Direction {
  std::vector<double> distance;  // per sample of the source
  std::vector<double> radius;    // target radius at the nearest point
  double mean = 0, max = 0, covered = 1;
};

Direction measure(const std::vector<Sample>& from, const Target& to, double tol) {
  Direction d;
  d.distance.resize(from.size());
  d.radius.resize(from.size());
  double weight = 0, sum = 0, near = 0, plain = 0;
  std::size_t nodes = 0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    auto [dist, r] = to.query(from[i].position);
    d.distance[i] = dist;
    d.radius[i] = r;
    d.max = std::max(d.max, dist);
    weight += from[i].length;
    sum += from[i].length * dist;
    if (dist <= tol) near += from[i].length;
    if (from[i].length == 0) {
      plain += dist;
      ++nodes;
    }
  }
  // A skeleton without length is measured by its nodes alone.
  if (weight > 0) {
    d.mean = sum / weight;
    d.covered = near / weight;
  } else if (nodes > 0) {
    d.mean = plain / static_cast<double>(nodes);
    d.covered = static_cast<double>(std::count_if(d.distance.begin(), d.distance.end(),
                                                  [&](double x) { return x <= tol; })) /
                static_cast<double>(nodes);
  }
  return d;
}

std::optional<double> median(std::vector<double> v) {
  if (v.empty()) return std::nullopt;
  std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return (lower + upper) / 2;
}

constexpr std::array<double, 4> kDiameterBounds = {0.02, 0.05, 0.10, 0.20};
constexpr std::array<const char*, 5> kDiameterNames = {"<2cm", "2-5cm", "5-10cm", "10-20cm",
                                                       ">=20cm"};

std::size_t diameter_class(double diameter) {
  std::size_t c = 0;
  while (c < kDiameterBounds.size() && diameter >= kDiameterBounds[c]) ++c;
  return c;
}

struct Fork {
  Eigen::Vector3d position;
  ForkType type;
  double radius;
  bool thick;  // at least two child edges of diameter >= the comparison's min_diameter
};

std::vector<Fork> fork_list(const core::Skeleton& s, double min_diameter) {
  std::vector<std::vector<std::size_t>> c = children(s);
  std::vector<Fork> f;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (c[i].size() < 2) continue;
    const auto thick = std::count_if(c[i].begin(), c[i].end(), [&](std::size_t k) {
      return 2 * s.nodes[k].radius >= min_diameter;
    });
    f.push_back({s.nodes[i].position, fork_type(c[i].size()), s.nodes[i].radius, thick >= 2});
  }
  return f;
}

// The length-weighted median radius of the samples.
double median_radius(const std::vector<Sample>& samples) {
  std::vector<std::pair<double, double>> r;
  double total = 0;
  for (const Sample& s : samples)
    if (s.length > 0) r.emplace_back(s.radius, s.length), total += s.length;
  std::sort(r.begin(), r.end());
  double acc = 0;
  for (auto [radius, length] : r)
    if ((acc += length) >= total / 2) return radius;
  return 0;
}

// Radius errors where the truth is matched within tol, overall, on the thicker half and by
// diameter class; and the recall of the edges of diameter >= min_diameter.
void compare_radii(Comparison& c, const core::Skeleton& truth, const std::vector<Sample>& samples,
                   const Direction& to_other, double tol, double min_diameter) {
  std::vector<double> all, thicker;
  std::array<std::vector<double>, 5> classes;
  const double half = median_radius(samples);
  double thick_length = 0, thick_near = 0;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    if (2 * truth.nodes[s.edge].radius >= min_diameter) {
      thick_length += s.length;
      if (to_other.distance[i] <= tol) thick_near += s.length;
    }
    if (s.length == 0 || s.radius <= 0 || !(to_other.distance[i] <= tol)) continue;
    double e = std::abs(to_other.radius[i] - s.radius) / s.radius;
    all.push_back(e);
    if (s.radius >= half) thicker.push_back(e);
    classes[diameter_class(2 * s.radius)].push_back(e);
  }
  c.min_diameter = min_diameter;
  c.thick_recall = thick_length > 0 ? thick_near / thick_length : 1.0;
  c.radius_median = median(std::move(all));
  c.radius_median_thicker_half = median(std::move(thicker));
  for (std::size_t k = 0; k < classes.size(); ++k) {
    c.by_diameter[k] = {kDiameterNames[k], classes[k].size(), median(std::move(classes[k]))};
  }
}

// Forks: all pairs within tol (or the truth fork's radius, when larger: a fork on a thick
// axis is a region that wide), nearest first, each fork used once.
void compare_forks(Comparison& c, const core::Skeleton& truth, const core::Skeleton& other,
                   double tol, double min_diameter) {
  std::vector<Fork> tf = fork_list(truth, min_diameter), of = fork_list(other, 0);
  std::vector<Eigen::Vector3d> op(of.size());
  for (std::size_t j = 0; j < of.size(); ++j) op[j] = of[j].position;
  KdTree ot(op);
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t i = 0; i < tf.size(); ++i) {
    ot.within(tf[i].position, std::max(tol, tf[i].radius), [&](std::size_t j) {
      pairs.emplace_back((tf[i].position - of[j].position).norm(), i, j);
    });
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> tused(tf.size(), false), oused(of.size(), false);
  for (const auto& [dist, i, j] : pairs) {
    if (tused[i] || oused[j]) continue;
    tused[i] = oused[j] = true;
    ++c.matched_forks;
    ++c.fork_confusion[static_cast<std::size_t>(tf[i].type)][static_cast<std::size_t>(of[j].type)];
  }
  c.truth_forks = tf.size();
  std::size_t thick_matched = 0;
  for (std::size_t i = 0; i < tf.size(); ++i)
    if (tf[i].thick) ++c.thick_truth_forks, thick_matched += tused[i];
  c.thick_fork_recall = c.thick_truth_forks == 0 ? 1.0
                                                 : static_cast<double>(thick_matched) /
                                                       static_cast<double>(c.thick_truth_forks);
  c.other_forks = of.size();
  c.fork_recall =
      tf.empty() ? 1.0 : static_cast<double>(c.matched_forks) / static_cast<double>(tf.size());
  c.fork_precision =
      of.empty() ? 1.0 : static_cast<double>(c.matched_forks) / static_cast<double>(of.size());
}

}  // namespace

ForkType fork_type(std::size_t children) {
  if (children <= 2) return ForkType::Y;
  if (children == 3) return ForkType::K;
  return ForkType::N;
}

Comparison compare(const core::Skeleton& truth, const core::Skeleton& other, double tol,
                   double min_diameter, core::Radii radii) {
  if (!(tol > 0) || !std::isfinite(tol)) {
    throw SkeletonError(fmt::format("comparison tolerance {} is not a positive number", tol));
  }
  if (!(min_diameter >= 0) || !std::isfinite(min_diameter)) {
    throw SkeletonError(fmt::format("minimum diameter {} is not a number >= 0", min_diameter));
  }
  Comparison c;
  c.tolerance = tol;
  c.truth_nodes = truth.nodes.size();
  c.other_nodes = other.nodes.size();
  double step = tol / 2;
  Target t(truth, radii, step);
  Target o(other, radii, step);

  Direction to_other = measure(t.samples, o, tol);
  Direction to_truth = measure(o.samples, t, tol);
  c.recall = to_other.covered;
  c.precision = to_truth.covered;
  c.chamfer = (to_other.mean + to_truth.mean) / 2;
  c.hausdorff = std::max(to_other.max, to_truth.max);

  compare_radii(c, truth, t.samples, to_other, tol, min_diameter);
  compare_forks(c, truth, other, tol, min_diameter);

  double lt = total_length(truth), lo = total_length(other);
  c.length_ratio = lt > 0 ? lo / lt : (lo > 0 ? kInf : 1.0);
  return c;
}

std::string to_json(const Comparison& c) {
  using Json = nlohmann::ordered_json;
  auto number = [](double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); };
  auto optional = [&](const std::optional<double>& x) {
    return x.has_value() ? number(*x) : Json(nullptr);
  };
  Json j;
  j["tolerance"] = number(c.tolerance);
  j["recall"] = number(c.recall);
  j["precision"] = number(c.precision);
  j["chamfer"] = number(c.chamfer);
  j["hausdorff"] = number(c.hausdorff);
  Json classes = Json::array();
  for (const DiameterClass& d : c.by_diameter) {
    classes.push_back({{"class", d.name}, {"count", d.count}, {"median", optional(d.median)}});
  }
  j["radius_error"] = {{"median", optional(c.radius_median)},
                       {"thicker_half", optional(c.radius_median_thicker_half)},
                       {"by_diameter", classes}};
  j["fork_recall"] = number(c.fork_recall);
  j["fork_precision"] = number(c.fork_precision);
  Json confusion = Json::object();
  for (std::size_t r = 0; r < 3; ++r) {
    Json row = Json::object();
    for (std::size_t k = 0; k < 3; ++k) row[kForkTypeNames[k]] = c.fork_confusion[r][k];
    confusion[kForkTypeNames[r]] = row;
  }
  j["fork_confusion"] = confusion;
  j["thick"] = {{"min_diameter", number(c.min_diameter)},
                {"recall", number(c.thick_recall)},
                {"fork_recall", number(c.thick_fork_recall)},
                {"truth_forks", c.thick_truth_forks}};
  j["length_ratio"] = number(c.length_ratio);
  j["nodes"] = {{"truth", c.truth_nodes}, {"other", c.other_nodes}};
  return j.dump(2);
}

}  // namespace lsys::skeleton
