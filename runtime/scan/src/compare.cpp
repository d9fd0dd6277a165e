// compare_clouds(): the two clouds' shapes, their occupied voxels (one sorted set each), the
// silhouettes as projections of those voxels (a pixel of side v is the shadow of a column of
// voxels of side v on the same grid), and the height profiles counted from the same sets.
#include "lsys/scan/compare.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "json.hpp"

namespace lsys::scan {

namespace {

constexpr double kFootPercentile = 0.5;  // a few stray points below the tree do not set the foot
constexpr double kTopPercentile = 99.5;  // nor a few above it its top
constexpr double kWidthLow = 1, kWidthHigh = 99;  // the crown's extent, without its outliers
constexpr double kCrownFrom = 0.1;  // the part of the height below the crown (the stem's foot)
// A voxel index is clamped to ±2^53 (where doubles stop being exact integers), so that a point
// absurdly far from a tiny reference cannot overflow; such points are outliers in any case.
constexpr double kMaxIndex = 9007199254740992.0;

// The nearest-rank percentile of `values` (reordered); `values` is not empty.
double percentile(std::vector<double>& values, double p) {
  const auto rank =
      static_cast<std::size_t>(std::llround(p / 100 * static_cast<double>(values.size() - 1)));
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(rank),
                   values.end());
  return values[rank];
}

Eigen::Vector3d point(const core::PointCloud& c, std::size_t i) {
  return c.points[i].cast<double>();
}

double crown_width(const core::PointCloud& c, double crown_z) {
  const double r = std::numbers::sqrt2 / 2;
  constexpr std::size_t kDirections = 4;  // 0, 45, 90 and 135 degrees from +x
  const std::array<std::array<double, 2>, kDirections> directions{
      {{1, 0}, {r, r}, {0, 1}, {-r, r}}};
  double sum = 0;
  std::vector<double> along;
  for (const auto& [dx, dy] : directions) {
    along.clear();
    for (std::size_t i = 0; i < c.points.size(); ++i) {
      const Eigen::Vector3d p = point(c, i);
      if (p.z() >= crown_z) along.push_back(dx * p.x() + dy * p.y());
    }
    const double low = percentile(along, kWidthLow);
    sum += percentile(along, kWidthHigh) - low;
  }
  return sum / kDirections;
}

// A voxel (or a pixel, with a 0 third index) as (band, i, j), so that a sorted set of voxels
// runs band by band.
using Cell = std::array<std::int64_t, 3>;

std::int64_t index_of(double coordinate, double v) {
  return static_cast<std::int64_t>(std::clamp(std::floor(coordinate / v), -kMaxIndex, kMaxIndex));
}

std::vector<Cell> sorted_set(std::vector<Cell> cells) {
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  return cells;
}

std::vector<Cell> voxels_of(const core::PointCloud& c, const Eigen::Vector3d& foot, double v) {
  std::vector<Cell> cells;
  cells.reserve(c.points.size());
  for (std::size_t i = 0; i < c.points.size(); ++i) {
    const Eigen::Vector3d p = point(c, i) - foot;
    cells.push_back({index_of(p.z(), v), index_of(p.x(), v), index_of(p.y(), v)});
  }
  return sorted_set(std::move(cells));
}

// The pixels of a projection: each voxel's indices `a` and `b` (of 0 band, 1 x, 2 y).
std::vector<Cell> projection(const std::vector<Cell>& voxels, int a, int b) {
  std::vector<Cell> cells;
  cells.reserve(voxels.size());
  for (const Cell& voxel : voxels) cells.push_back({voxel[a], voxel[b], 0});
  return sorted_set(std::move(cells));
}

double iou(const std::vector<Cell>& a, const std::vector<Cell>& b) {
  std::size_t common = 0;
  for (auto i = a.begin(), j = b.begin(); i != a.end() && j != b.end();) {
    if (*i < *j) {
      ++i;
    } else if (*j < *i) {
      ++j;
    } else {
      ++common, ++i, ++j;
    }
  }
  return static_cast<double>(common) / static_cast<double>(a.size() + b.size() - common);
}

// A height profile: (band, occupied voxels) for the bands from 0 up that have any.
using Profile = std::vector<std::pair<std::int64_t, double>>;

Profile profile_of(const std::vector<Cell>& voxels) {
  Profile p;
  for (const Cell& voxel : voxels) {
    if (voxel[0] < 0) continue;
    if (p.empty() || p.back().first != voxel[0]) p.emplace_back(voxel[0], 0);
    ++p.back().second;
  }
  return p;
}

// Every one of the `bands` bands has the same count (none of them any, or all the same).
bool constant(const Profile& p, std::int64_t bands) {
  if (p.empty()) return true;
  if (static_cast<std::int64_t>(p.size()) != bands) return false;
  return std::all_of(p.begin(), p.end(), [&](const auto& b) { return b.second == p[0].second; });
}

// The Pearson correlation over bands 0 to the highest of either, from the sums over the bands
// that have voxels (the others add nothing to them but count in n).
double correlation(const Profile& a, const Profile& b) {
  const std::int64_t bands =
      std::max(a.empty() ? 0 : a.back().first + 1, b.empty() ? 0 : b.back().first + 1);
  const bool flat_a = constant(a, bands), flat_b = constant(b, bands);
  if (flat_a || flat_b) return flat_a && flat_b ? 1 : 0;
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (const auto& [band, count] : a) {
    sa += count;
    saa += count * count;
  }
  for (const auto& [band, count] : b) {
    sb += count;
    sbb += count * count;
  }
  for (auto i = a.begin(), j = b.begin(); i != a.end() && j != b.end();) {
    if (i->first < j->first) {
      ++i;
    } else if (j->first < i->first) {
      ++j;
    } else {
      sab += i->second * j->second;
      ++i, ++j;
    }
  }
  const auto n = static_cast<double>(bands);
  const double r = (n * sab - sa * sb) / std::sqrt((n * saa - sa * sa) * (n * sbb - sb * sb));
  return std::clamp(r, -1.0, 1.0);
}

}  // namespace

CloudShape shape_of(const core::PointCloud& cloud, const std::string& name) {
  if (cloud.points.empty()) throw CompareError(fmt::format("{}: no points to compare", name));
  const std::size_t n = cloud.points.size();
  CloudShape s;
  s.points = n;
  std::vector<double> values(n);
  for (std::size_t i = 0; i < n; ++i) values[i] = point(cloud, i).z();
  const double foot_z = percentile(values, kFootPercentile);
  s.height = percentile(values, kTopPercentile) - foot_z;
  const double slice_top = foot_z + s.height / kVoxelsPerHeight;
  std::vector<double> xs, ys;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d p = point(cloud, i);
    if (p.z() < foot_z || p.z() > slice_top) continue;
    xs.push_back(p.x());
    ys.push_back(p.y());
  }
  s.foot = {percentile(xs, 50), percentile(ys, 50), foot_z};
  s.crown_width = crown_width(cloud, foot_z + kCrownFrom * s.height);
  return s;
}

CloudShape reference_shape(const core::PointCloud& cloud, const std::string& name) {
  CloudShape s = shape_of(cloud, name);
  if (!(s.height > 0))
    throw CompareError(fmt::format(
        "{}: the cloud has no height (its points lie in one horizontal plane), so it sets no "
        "scale to compare at",
        name));
  return s;
}

CloudComparison compare_clouds(const core::PointCloud& reference, const core::PointCloud& other,
                               const std::string& reference_name, const std::string& other_name) {
  const CloudShape ref = reference_shape(reference, reference_name);
  const CloudShape oth = shape_of(other, other_name);
  CloudComparison c;
  c.reference_height = ref.height;
  c.other_height = oth.height;
  c.reference_width = ref.crown_width;
  c.other_width = oth.crown_width;
  c.reference_points = ref.points;
  c.other_points = oth.points;
  c.height_ratio = oth.height / ref.height;
  c.crown_width_ratio = oth.crown_width / ref.crown_width;
  c.voxel = ref.height / kVoxelsPerHeight;
  const std::vector<Cell> a = voxels_of(reference, ref.foot, c.voxel);
  const std::vector<Cell> b = voxels_of(other, oth.foot, c.voxel);
  c.iou_3d = iou(a, b);
  SilhouetteIou& s = c.silhouette_iou;
  s.front = iou(projection(a, 1, 0), projection(b, 1, 0));
  s.side = iou(projection(a, 2, 0), projection(b, 2, 0));
  s.top = iou(projection(a, 1, 2), projection(b, 1, 2));
  s.mean = (s.front + s.side + s.top) / 3;
  c.profile_correlation = correlation(profile_of(a), profile_of(b));
  return c;
}

namespace detail {

nlohmann::ordered_json json_of(const CloudComparison& c) {
  using Json = nlohmann::ordered_json;
  auto number = [](double x) { return std::isfinite(x) ? Json(x) : Json(nullptr); };
  const SilhouetteIou& s = c.silhouette_iou;
  Json j;
  j["height_ratio"] = number(c.height_ratio);
  j["crown_width_ratio"] = number(c.crown_width_ratio);
  j["iou_3d"] = number(c.iou_3d);
  j["silhouette_iou"] = {{"front", number(s.front)},
                         {"side", number(s.side)},
                         {"top", number(s.top)},
                         {"mean", number(s.mean)}};
  j["profile_correlation"] = number(c.profile_correlation);
  j["height"] = {{"reference", number(c.reference_height)}, {"other", number(c.other_height)}};
  j["crown_width"] = {{"reference", number(c.reference_width)}, {"other", number(c.other_width)}};
  j["voxel"] = number(c.voxel);
  j["points"] = {{"reference", c.reference_points}, {"other", c.other_points}};
  return j;
}

}  // namespace detail

std::string to_json(const CloudComparison& c) {
  return detail::json_of(c).dump(2);
}

}  // namespace lsys::scan
