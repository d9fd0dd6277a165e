// measure_dbh(): the stem's profile of slice circles, its taper, a buttress and the point of
// measurement, and the diameter there.
#include "dbh.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "section.hpp"

namespace lsys::extract {
namespace {

constexpr double kStep = 0.1;              // between the profile's slices
constexpr double kLowest = 0.3;            // the profile's lowest slice above the foot
constexpr double kProfileTop = 8;          // its highest, and at most half the stem's height
constexpr double kFootRun = 0.5;           // a buttress is irregular from below this height
constexpr std::size_t kCirclePoints = 10;  // fewer points in a slice give no circle
constexpr double kNearStem = 1.5;          // times the slice's median distance from the stem
constexpr int kTrims = 5;                  // rounds of the circle's trimming
constexpr double kExact = 1e-3;       // off the circle by less than this share of its radius: on it
constexpr double kFlange = 0.2;       // points beyond (1 + kFlange) times the circle's radius...
constexpr double kFlangeShare = 0.2;  // ...that many of the slice's: a flange, irregular

// The circle (centre, radius) that fits points in the least-squares algebraic sense (Kåsa):
// x² + y² + D x + E y + F = 0.
struct Circle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0;
};
Circle fit_circle(const std::vector<Eigen::Vector2d>& p) {
  Eigen::MatrixXd a(static_cast<Eigen::Index>(p.size()), 3);
  Eigen::VectorXd b(static_cast<Eigen::Index>(p.size()));
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    a.row(r) << p[i].x(), p[i].y(), 1;
    b(r) = -p[i].squaredNorm();
  }
  const Eigen::Vector3d x = a.colPivHouseholderQr().solve(b);
  Circle c;
  c.centre = -x.head<2>() / 2;
  c.radius = std::sqrt(std::max(0.0, c.centre.squaredNorm() - x(2)));
  return c;
}

// One slice of the profile: its circle, the RMS distance of the points kept from it, how
// many were kept, and the share of the slice's points beyond the flange distance.
struct Slice {
  double height = 0;
  bool fitted = false;
  Circle circle;
  double rms = 0, flanged = 0;
  std::size_t points = 0;
  double outer = 0;        // the 90th percentile of the slice's distances from the circle's centre
  double expected = 0;     // the diameter the stem's taper predicts here
  bool swollen = false;    // wider than the taper predicts
  bool irregular = false;  // swollen or flanged
};

// The stem's centre and radius at height h above the foot, between its skeleton points;
// false when the stem does not reach h.
bool stem_at(const Axis& stem, double h, Eigen::Vector3d& centre, double& radius) {
  std::size_t at = 0;
  while (at + 1 < stem.points.size() && stem.points[at].z() < h) ++at;
  if (stem.points[at].z() < h) return false;
  centre = stem.points[at];
  radius = stem.radius[at];
  if (at > 0 && stem.points[at].z() > stem.points[at - 1].z()) {
    const double t =
        (h - stem.points[at - 1].z()) / (stem.points[at].z() - stem.points[at - 1].z());
    centre =
        stem.points[at - 1] + std::clamp(t, 0.0, 1.0) * (stem.points[at] - stem.points[at - 1]);
  }
  return true;
}

// A circle fitted to the slice's points near the stem at `centre` (within three times its
// measured radius, at least 10 cm); most of them are the stem's surface, so points beyond 1.5
// times their median distance from the skeleton's stem are a branch's or a leaf's, and the
// circle is trimmed a few times of points farther than twice the RMS distance from it.
Slice fit_slice(std::vector<Eigen::Vector2d> slice, const Eigen::Vector2d& centre,
                double stem_radius) {
  Slice s;
  const double reach = std::max(0.1, 3 * stem_radius);
  std::erase_if(slice, [&](const Eigen::Vector2d& p) { return (p - centre).norm() > reach; });
  if (slice.size() < kCirclePoints) return s;
  const std::vector<Eigen::Vector2d> all = slice;
  std::vector<double> distance;
  for (const Eigen::Vector2d& p : slice) distance.push_back((p - centre).norm());
  const double near = kNearStem * median(distance);
  std::erase_if(slice, [&](const Eigen::Vector2d& p) { return (p - centre).norm() > near; });
  if (slice.size() < kCirclePoints) return s;
  Circle c = fit_circle(slice);
  for (int round = 0;; ++round) {
    double sum = 0;
    for (const Eigen::Vector2d& p : slice) sum += std::pow((p - c.centre).norm() - c.radius, 2);
    s.rms = std::sqrt(sum / static_cast<double>(slice.size()));
    if (round == kTrims) break;
    std::vector<Eigen::Vector2d> kept;
    for (const Eigen::Vector2d& p : slice)
      if (std::abs((p - c.centre).norm() - c.radius) <= std::max(2 * s.rms, kExact * c.radius))
        kept.push_back(p);
    if (kept.size() < kCirclePoints || kept.size() == slice.size()) break;
    slice = std::move(kept);
    c = fit_circle(slice);
  }
  s.fitted = true;
  s.circle = c;
  s.points = slice.size();
  const auto beyond = std::count_if(all.begin(), all.end(), [&](const Eigen::Vector2d& p) {
    return (p - c.centre).norm() > (1 + kFlange) * c.radius;
  });
  s.flanged = static_cast<double>(beyond) / static_cast<double>(all.size());
  distance.clear();
  for (const Eigen::Vector2d& p : all) distance.push_back((p - c.centre).norm());
  const auto tenth = distance.begin() +
                     static_cast<std::ptrdiff_t>(0.9 * static_cast<double>(distance.size() - 1));
  std::nth_element(distance.begin(), tenth, distance.end());
  s.outer = *tenth;
  return s;
}

// The profile: slices every kStep from kLowest up to `top` above the foot.
std::vector<Slice> profile(const Tree& tree, const core::PointCloud& cloud, const Axis& stem,
                           double top) {
  const double foot = tree.skeleton.front().position.z();
  const auto n = static_cast<std::size_t>(std::floor((top - kLowest) / kStep + 1e-9)) + 1;
  std::vector<std::vector<Eigen::Vector2d>> buckets(n);
  auto height = [](std::size_t k) { return kLowest + kStep * static_cast<double>(k); };
  for (std::uint32_t i : tree.points) {
    const Eigen::Vector3d p = cloud.points[i].cast<double>();
    const double k = std::round((p.z() - foot - kLowest) / kStep);
    if (k < 0 || k >= static_cast<double>(n)) continue;
    const auto at = static_cast<std::size_t>(k);
    if (std::abs(p.z() - foot - height(at)) <= kDbhSlice) buckets[at].push_back(p.head<2>());
  }
  const Eigen::Vector2d root = tree.skeleton.front().position.head<2>();
  std::vector<Slice> out;
  for (std::size_t k = 0; k < n; ++k) {
    Eigen::Vector3d centre;
    double radius = 0;
    if (!stem_at(stem, height(k), centre, radius)) break;
    Slice s = fit_slice(std::move(buckets[k]), root + centre.head<2>(), radius);
    s.height = height(k);
    out.push_back(s);
  }
  return out;
}

// Marks the slices that are wider than the stem's taper (a straight line through the
// diameters of the profile's upper half, by Theil and Sen's medians, never widening upward)
// predicts, or that spread flanges.
void mark_irregular(std::vector<Slice>& slices) {
  if (slices.empty()) return;
  std::vector<const Slice*> upper;
  const double middle = (slices.front().height + slices.back().height) / 2;
  for (const Slice& s : slices)
    if (s.fitted && s.height >= middle) upper.push_back(&s);
  if (upper.size() < 2) return;
  std::vector<double> slopes, intercepts;
  for (std::size_t i = 0; i < upper.size(); ++i)
    for (std::size_t j = i + 1; j < upper.size(); ++j)
      slopes.push_back(2 * (upper[j]->circle.radius - upper[i]->circle.radius) /
                       (upper[j]->height - upper[i]->height));
  const double slope = std::min(0.0, median(slopes));
  for (const Slice* s : upper) intercepts.push_back(2 * s->circle.radius - slope * s->height);
  const double intercept = median(intercepts);
  for (Slice& s : slices) {
    s.expected = intercept + slope * s.height;
    s.swollen = s.fitted && 2 * s.circle.radius > (1 + kSwell) * s.expected;
    s.irregular = s.swollen || (s.fitted && s.flanged > kFlangeShare);
  }
}

// The top of a buttress: of the run of irregular slices that starts at the foot (below
// kFootRun), a gap of one regular slice allowed, and whose outer extent widens toward the
// ground by more than kSwell of the taper's radius (a stem whose radius steps down at a fork
// is as wide over its lower part: no buttress); negative when there is none.
double buttress_top(const std::vector<Slice>& slices) {
  const Slice *first = nullptr, *top = nullptr;
  for (const Slice& s : slices) {
    if (s.irregular) {
      if (top || s.height < kFootRun) top = &s;
      if (!first) first = top;
    } else if (top ? s.height - top->height > 1.5 * kStep : s.height >= kFootRun) {
      break;
    }
  }
  if (!top || 2 * (first->outer - top->outer) <= kSwell * top->expected) return -1;
  return top->height;
}

}  // namespace

void measure_dbh(const Tree& tree, const core::PointCloud& cloud, const Axis& stem,
                 Measurements& m) {
  Eigen::Vector3d centre;
  double radius = 0;
  if (!stem_at(stem, kBreastHeight, centre, radius)) return;
  const double top = std::min(kProfileTop, stem.points.back().z() / 2);
  std::vector<Slice> slices = profile(tree, cloud, stem, std::max(top, kBreastHeight));
  mark_irregular(slices);
  const double buttress = buttress_top(slices);
  double at = kBreastHeight;
  if (buttress + kAboveButtress > kBreastHeight) {
    m.buttress = buttress;
    at = buttress + kAboveButtress;
  }
  m.dbh_height = at;
  auto s = std::min_element(slices.begin(), slices.end(), [&](const Slice& a, const Slice& b) {
    return std::abs(a.height - at) < std::abs(b.height - at);
  });
  if (s == slices.end() || std::abs(s->height - at) > kStep / 2) return;  // above the profile
  // A bulge at the point of measurement (a branch's collar, a wound): the first slice above it
  // that is not swollen. (Flanges alone do not move it: a twig or a leaf beside the stem
  // spreads a slice as much.)
  auto regular = std::find_if(s, slices.end(), [](const Slice& x) { return !x.swollen; });
  if (regular != slices.end()) s = regular;
  m.dbh_height = s->height;
  m.dbh_points = s->points;
  if (!s->fitted) return;
  m.dbh = 2 * s->circle.radius;
  m.dbh_residual = s->rms;
}

}  // namespace lsys::extract
