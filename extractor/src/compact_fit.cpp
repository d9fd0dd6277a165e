// fit_compact(): compact mode's model of a tree (emit_compact.cpp writes it). The tree is cut
// into axes (axes.hpp); the axes that carry the most branch length, at most a table's worth,
// are its limbs, written one by one (cut where one strays from an arc), and the others are
// summarised by order as what generates them. Each limb grows as an arc of constant
// curvature through its measured ends, bulging as the measured axis does. Rolls and angles are
// relative to the turtle's frame where a limb starts, which the fit follows with the turtle's own
// frame code (follow.hpp), module by module as the grammar's derivation draws them. All statistics
// of the other axes are medians: on a real scan's skeleton a few short, noisy axes would pull a
// mean far from the typical value.
#include <algorithm>
#include <cmath>
#include <optional>
#include <queue>

#include "axes.hpp"
#include "emit_support.hpp"
#include "follow.hpp"
#include "lsys/extractor/emit.hpp"

namespace lsys::extract {
namespace {

using Limb = CompactStatistics::Limb;

constexpr std::size_t kMaxLimbs = 64;  // the entries of a table
constexpr int kBands = 8, kSectors = 8;
constexpr int kDigits = 6;  // significant digits of fitted values
// A limb that strays more than this fraction of the tree's height from its arc may be cut
// into limbs that continue one another.
constexpr double kStray = 1.0 / 50;
// Steps the derivation length is bounded by, in units of growth.
constexpr int kMaxSteps = 100000;
// The divergence when no two laterals follow on an axis: the golden angle (degrees).
constexpr double kGolden = 137.5;

double degrees(double radians) {
  return radians * 180 / M_PI;
}
double round(double v) {
  return emit::significant(v, kDigits);
}

struct Median {
  std::vector<double> values;
  void add(double v) { values.push_back(v); }
  double value(double fallback) const {
    if (values.empty()) return fallback;
    std::vector<double> v = values;
    const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
    std::nth_element(v.begin(), mid, v.end());
    if (v.size() % 2) return *mid;
    return (*mid + *std::max_element(v.begin(), mid)) / 2;
  }
};

double height(const Tree& tree) {
  double low = tree.skeleton.front().position.z(), high = low;
  for (const core::SkeletonNode& n : tree.skeleton) {
    low = std::min(low, n.position.z());
    high = std::max(high, n.position.z());
  }
  return high - low;
}

// The median distance between a skeleton node and its parent: the layer interval, which is
// what the tree was measured in.
double unit_of(const Tree& tree) {
  Median m;
  for (const core::SkeletonNode& n : tree.skeleton)
    if (n.parent >= 0)
      m.add((n.position - tree.skeleton[static_cast<std::size_t>(n.parent)].position).norm());
  return round(std::max(m.value(1), 1e-6));
}

// The limbs, chosen a table row at a time by what each row adds: a new limb (an axis whose
// parent is a limb, the stem first) adds its length; cutting a limb where it strays the most
// from its arc adds the length of it that strays more than `tolerance`. Returns the axes
// chosen and where each is cut.
struct Choice {
  std::vector<bool> chosen;
  std::vector<std::vector<std::size_t>> cuts;
};

Choice pick_limbs(const std::vector<Axis>& axes, double tolerance) {
  Choice c{std::vector<bool>(axes.size(), false),
           std::vector<std::vector<std::size_t>>(axes.size())};
  struct Option {
    double gain;
    std::size_t axis, from, to;  // a new limb: from == to == 0; a cut: the part's points
    bool operator<(const Option& o) const { return gain < o.gain; }
  };
  std::priority_queue<Option> options;
  auto add = [&](std::size_t k) {
    c.chosen[k] = true;
    for (std::size_t ch : axes[k].children) options.push({axes[ch].length(), ch, 0, 0});
  };
  auto part = [&](std::size_t k, std::size_t from, std::size_t to) {
    const Stray s = stray(axes[k], from, to, tolerance);
    if (s.length > 0) options.push({s.length, k, from, to});
  };
  add(0);
  part(0, 0, axes[0].points.size() - 1);
  for (std::size_t rows = 1; rows < kMaxLimbs && !options.empty();) {
    const Option o = options.top();
    options.pop();
    if (o.to == 0) {
      add(o.axis);
      part(o.axis, 0, axes[o.axis].points.size() - 1);
    } else {
      const std::size_t at = stray(axes[o.axis], o.from, o.to, tolerance).at;
      std::vector<std::size_t>& cuts = c.cuts[o.axis];
      cuts.insert(std::upper_bound(cuts.begin(), cuts.end(), at), at);
      part(o.axis, o.from, at);
      part(o.axis, at, o.to);
    }
    ++rows;
  }
  return c;
}

// The limbs laid out parents first, the limbs on one parent together by `position`.
std::vector<std::size_t> layout_of(const std::vector<Axis>& axes, const std::vector<bool>& chosen,
                                   const std::vector<double>& position) {
  std::vector<std::size_t> layout{0};
  for (std::size_t i = 0; i < layout.size(); ++i) {
    const std::size_t first = layout.size();
    for (std::size_t c : axes[layout[i]].children)
      if (chosen[c]) layout.push_back(c);
    std::stable_sort(layout.begin() + static_cast<std::ptrdiff_t>(first), layout.end(),
                     [&](std::size_t x, std::size_t y) { return position[x] < position[y]; });
  }
  return layout;
}

// Follows the turtle through the limbs as the grammar's derivation draws them, and fits each
// limb's roll, angle and bend from the frame the turtle has where it starts.
class Limbs {
 public:
  Limbs(const std::vector<Axis>& axes, const std::vector<bool>& chosen, double unit)
      : axes_(axes), unit_(unit) {
    std::vector<double> position(axes.size(), 0);
    for (std::size_t k = 0; k < axes.size(); ++k) position[k] = axes[k].position;
    // Where a limb starts on the regrown parent is where the parent's arc passes nearest to
    // the measured start, which can order the limbs on a parent otherwise: a first run finds
    // those positions, the second follows the turtle through the limbs in their order.
    for (int run = 0; run < 2; ++run) {
      layout_ = layout_of(axes, chosen, position);
      follow();
      for (std::size_t j = 0; j < layout_.size(); ++j) position[layout_[j]] = limbs_[j].position;
    }
  }
  std::vector<Limb> limbs() && { return std::move(limbs_); }

 private:
  void follow() {
    limbs_.assign(layout_.size(), Limb{});
    std::vector<std::size_t> index(axes_.size(), layout_.size());
    for (std::size_t j = 0; j < layout_.size(); ++j) index[layout_[j]] = j;
    for (std::size_t j = 0; j < layout_.size(); ++j) {
      const Axis& a = axes_[layout_[j]];
      Limb& l = limbs_[j];
      l.order = a.order;
      l.width = round(2 * a.radius.front());
      l.end_width = round(2 * a.radius.back());
      l.first = layout_.size();
      for (std::size_t c : a.children)
        if (index[c] < layout_.size()) {
          l.first = std::min(l.first, index[c]);
          limbs_[index[c]].parent = static_cast<int>(j);
        }
    }
    Turtle t;
    start(0, t);
  }

  // Limb j from turtle t at its start: /(Roll) &(Angle) /(Twist), then its growth. Its arc
  // (fit_arc) turns by 4 atan(2 sagitta / chord) from a start direction half that turn from
  // the chord toward the arc's side, bending away from that side.
  void start(std::size_t j, Turtle t) {
    const Axis& a = axes_[layout_[j]];
    Limb& l = limbs_[j];
    const Eigen::Vector3d chord = a.points.back() - a.points.front();
    const double length = chord.norm();
    const ArcFit arc = fit_arc(a, 0, a.points.size() - 1);
    const double half = length > 0 ? 2 * std::atan(2 * arc.sagitta / length) : 0;
    const Eigen::Vector3d along = length > 0 ? Eigen::Vector3d(chord / length) : t.frame.heading;
    const Eigen::Vector3d aim = std::cos(half) * along + std::sin(half) * arc.side;
    const Eigen::Vector3d bend = std::sin(half) * along - std::cos(half) * arc.side;
    l.roll = roll_toward(t, aim);
    t.roll_right(l.roll);
    l.angle = round(degrees(std::acos(std::clamp(aim.dot(t.frame.heading), -1.0, 1.0))));
    t.pitch_down(l.angle);
    l.twist = half > 1e-9 ? roll_toward(t, bend) : 0;
    t.roll_right(l.twist);
    l.length = round(std::max(half > 1e-9 ? length * half / std::sin(half) : length, unit_ * 1e-3));
    l.bend = round(degrees(2 * half) / l.length);
    // The limbs on it where its arc passes nearest to where they start, in their order.
    double before = 0;
    for (std::size_t c = l.first; c < limbs_.size() && limbs_[c].parent == static_cast<int>(j); ++c)
      before = limbs_[c].position =
          std::max(before, nearest(t, l, axes_[layout_[c]].points.front()));
    grow(j, t);
  }

  // Limb j's growth as the derivation draws it: pieces of unit_ from its start, each split at
  // the limbs on it, each part !(w) &(Bend x / 2) F(x) &(Bend x / 2), a limb in brackets
  // after its part.
  void grow(std::size_t j, Turtle t) {
    const Limb l = limbs_[j];
    std::size_t c = l.first;
    for (double s = 0; s < l.length;) {
      const double e = std::min(s + unit_, l.length);
      for (;
           c < limbs_.size() && limbs_[c].parent == static_cast<int>(j) && limbs_[c].position <= e;
           ++c) {
        part(t, l, limbs_[c].position - s);
        s = limbs_[c].position;
        Turtle inner = t;
        inner.orthonormalize();
        start(c, inner);
        t.orthonormalize();
      }
      part(t, l, e - s);
      s = e;
    }
  }

  // The roll '/' that brings direction d under the turtle's heading, in the plane of H and -U
  // (0 when d is along H).
  static double roll_toward(const Turtle& t, const Eigen::Vector3d& d) {
    const double x = -d.dot(t.frame.left), y = -d.dot(t.frame.up);
    return std::hypot(x, y) > 1e-9 * d.norm() ? round(degrees(std::atan2(x, y))) : 0;
  }

  // The arc length of limb l, from turtle t at its start, where it passes nearest to p.
  double nearest(Turtle t, const Limb& l, const Eigen::Vector3d& p) const {
    constexpr int kSamples = 8;  // a unit
    double best = 0, distance = (t.position - p).norm();
    for (double s = 0; s < l.length;) {
      const double e = std::min(s + unit_, l.length);
      for (int i = 1; i <= kSamples; ++i) {
        const double x = (e - s) * i / kSamples;
        const double d = (t.position + t.frame.heading * x - p).norm();
        if (d < distance) distance = d, best = s + x;
      }
      part(t, l, e - s);
      s = e;
    }
    return round(std::min(best, l.length));
  }

  void part(Turtle& t, const Limb& l, double x) const {
    t.orthonormalize();  // !(w)
    t.pitch_down(l.bend * x / 2);
    t.forward(x);
    t.pitch_down(l.bend * x / 2);
  }

  const std::vector<Axis>& axes_;
  double unit_;
  std::vector<std::size_t> layout_;
  std::vector<Limb> limbs_;
};

// The statistics by order of the axes that are not limbs and at least a unit long.
// The roll of direction d about heading h from the side of h that faces down (degrees), as
// the turtle's '/' turns it after '$' (which makes its left vector horizontal). Where h is
// vertical '$' leaves the frame as it is; there it is the turtle's first frame's, L = -X and
// U = -Y, which a vertical stem keeps.
double roll_from_down(const Eigen::Vector3d& h, const Eigen::Vector3d& d) {
  const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(h);
  const Eigen::Vector3d l = left.norm() < 1e-9 ? Eigen::Vector3d(-1, 0, 0) : left.normalized();
  const Eigen::Vector3d u = left.norm() < 1e-9 ? Eigen::Vector3d(0, -1, 0) : h.cross(l);
  return degrees(std::atan2(-d.dot(l), -d.dot(u)));
}

double elevation(const Eigen::Vector3d& d) {
  return degrees(std::asin(std::clamp(d.z(), -1.0, 1.0)));
}

// The statistics by order of the axes that are not limbs and at least a unit long: how often
// an axis's unit sprouts one (by the parent's order), and of the laterals by their own order
// their angle from the parent, roll from its down side, divergence from the lateral before,
// length, diameter over length (at most the parent's) and fall per unit of length (the drop
// of their elevation).
CompactStatistics::Orders fit_orders(const std::vector<Axis>& axes, const std::vector<bool>& limb,
                                     int orders, double unit) {
  const auto n = static_cast<std::size_t>(orders);
  std::vector<Median> angle(n), phase(n), length(n), slenderness(n), bend(n), divergence(n);
  std::vector<double> laterals(n, 0), units(n, 0);
  for (const Axis& a : axes) {
    const auto o = static_cast<std::size_t>(std::min(a.order, orders - 1));
    units[o] += a.length() / unit;
    std::optional<Eigen::Vector3d> previous;
    for (std::size_t ci : a.children) {
      const Axis& c = axes[ci];
      if (limb[ci] || c.length() < unit) continue;
      const Eigen::Vector3d h = direction(a, c.position - unit, c.position + unit);
      const double l = c.length();
      const Eigen::Vector3d start = direction(c, 0, std::min(2 * unit, l / 2));
      const Eigen::Vector3d end = direction(c, l - std::max(unit, l / 4), l);
      Eigen::Vector3d across = start - start.dot(h) * h;
      if (across.norm() > 1e-9) {
        across.normalize();
        if (previous)
          divergence[o].add(
              std::abs(degrees(std::atan2(h.dot(previous->cross(across)), previous->dot(across)))));
        previous = across;
      }
      laterals[o] += 1;
      const auto oc = static_cast<std::size_t>(std::min(c.order, orders - 1));
      angle[oc].add(degrees(std::acos(std::clamp(start.dot(h), -1.0, 1.0))));
      phase[oc].add(std::abs(roll_from_down(h, start)));
      bend[oc].add((elevation(start) - elevation(end)) / l);
      length[oc].add(l);
      slenderness[oc].add(2 * c.radius.front() / l);
    }
  }
  CompactStatistics::Orders f;
  for (std::size_t o = 0; o < n; ++o) {
    const bool last = o + 1 == n;
    f.lateral.push_back(
        last || units[o] <= 0 ? 0 : emit::fixed(std::min(1.0, laterals[o] / units[o]), kDigits));
    f.divergence.push_back(round(divergence[o].value(o ? f.divergence[o - 1] : kGolden)));
    f.phase.push_back(round(phase[o].value(o ? f.phase[o - 1] : 90)));
    f.angle.push_back(round(angle[o].value(o ? f.angle[o - 1] : 45)));
    f.length.push_back(round(length[o].value(o ? f.length[o - 1] : unit)));
    f.slenderness.push_back(round(slenderness[o].value(o ? f.slenderness[o - 1] : 0.05)));
    f.bend.push_back(round(bend[o].value(o ? f.bend[o - 1] : 0)));
  }
  return f;
}

// The length a lateral of order o is expected to carry, itself and what it sprouts, when a
// unit of an axis of order o sprouts one with chance scale * lateral[o] (at most 1).
double carried(const CompactStatistics::Orders& f, double unit, double scale, std::size_t o) {
  if (o >= f.length.size()) return 0;
  const double chance = std::min(1.0, scale * f.lateral[o]);
  return f.length[o] * (1 + chance / unit * carried(f, unit, scale, o + 1));
}

// The length the limbs are expected to sprout.
double sprouted(const CompactStatistics& f, double scale) {
  double total = 0;
  for (const Limb& l : f.limbs) {
    const auto o = static_cast<std::size_t>(l.order);
    total += l.length / f.unit * std::min(1.0, scale * f.orders.lateral[o]) *
             carried(f.orders, f.unit, scale, o + 1);
  }
  return total;
}

// Scales the chances of a lateral (each at most 1) so that the limbs are expected to sprout
// as much length as the measured axes that are not limbs have: the statistics count the
// laterals at least a unit long, but the wood of the shorter ones and the laterals that the
// skeleton merged into a fork fill the crown too.
void calibrate(CompactStatistics& f, double measured) {
  constexpr double kMaxScale = 8;
  if (sprouted(f, 1) <= 0 || measured <= 0) return;
  double low = 0, high = kMaxScale;
  if (sprouted(f, high) <= measured) low = high;
  for (int i = 0; i < 40 && high - low > 1e-6; ++i) {
    const double mid = (low + high) / 2;
    (sprouted(f, mid) < measured ? low : high) = mid;
  }
  for (double& p : f.orders.lateral) p = emit::fixed(std::min(1.0, low * p), kDigits);
}

CompactStatistics::Envelope fit_envelope(const Tree& tree, double unit) {
  CompactStatistics::Envelope e;
  e.bands = kBands;
  e.sectors = kSectors;
  const Eigen::Vector3d root = tree.skeleton.front().position;
  for (const core::SkeletonNode& n : tree.skeleton)
    e.top = std::max(e.top, n.position.z() - root.z());
  e.top = round(e.top + unit / 2);
  std::vector<double> r(static_cast<std::size_t>(kBands * kSectors), 0);
  for (const core::SkeletonNode& n : tree.skeleton) {
    const Eigen::Vector3d p = n.position - root;
    const int band =
        std::clamp(static_cast<int>(std::floor(p.z() / (e.top / kBands))), 0, kBands - 1);
    const int sector = std::clamp(
        static_cast<int>(std::floor((std::atan2(p.y(), p.x()) / M_PI + 1) * kSectors / 2)), 0,
        kSectors - 1);
    double& cell = r[static_cast<std::size_t>(band * kSectors + sector)];
    cell = std::max(cell, std::hypot(p.x(), p.y()) + unit / 2);
  }
  for (double v : r) e.radius.push_back(round(v));
  return e;
}

// The steps from an axis's birth until it and everything generated on it have grown: an axis
// of order o and n units grows a unit a step, and may sprout a lateral at each unit, the last
// one in step n; a lateral of order o + 1 has a fixed length.
long age_of(const CompactStatistics& f, std::size_t o, double units) {
  const auto n = static_cast<long>(std::ceil(std::min(units, double(kMaxSteps))));
  if (n == 0 || o + 1 >= f.orders.lateral.size() || f.orders.lateral[o] <= 0) return n;
  return n + age_of(f, o + 1, f.orders.length[o + 1] / f.unit);
}

int fit_age(const CompactStatistics& f) {
  std::vector<long> born(f.limbs.size(), 0);
  long age = 0;
  for (std::size_t j = 0; j < f.limbs.size(); ++j) {
    const Limb& l = f.limbs[j];
    if (l.parent >= 0) {
      const double piece = std::max(0.0, std::ceil(l.position / f.unit) - 1);
      born[j] = born[static_cast<std::size_t>(l.parent)] + static_cast<long>(piece) + 1;
    }
    age = std::max(age, born[j] + age_of(f, static_cast<std::size_t>(l.order), l.length / f.unit));
  }
  return static_cast<int>(std::min<long>(age, kMaxSteps));
}

}  // namespace

CompactStatistics fit_compact(const Tree& tree) {
  const std::vector<Axis> axes = axes_of(tree);
  CompactStatistics f;
  f.unit = unit_of(tree);
  const Choice choice = pick_limbs(axes, height(tree) * kStray);
  const std::vector<Axis> pieces = split_axes(axes, choice.cuts);
  std::vector<bool> chosen(pieces.size(), false);
  for (std::size_t k = 0; k < pieces.size(); ++k) chosen[k] = choice.chosen[pieces[k].origin];
  f.limbs = Limbs(pieces, chosen, f.unit).limbs();
  const std::vector<bool>& limb = choice.chosen;
  int orders = 2;
  for (const Axis& a : axes) orders = std::max(orders, a.order + 1);
  for (const Limb& l : f.limbs) orders = std::max(orders, l.order + 2);
  f.orders = fit_orders(axes, limb, std::min<int>(orders, static_cast<int>(kMaxLimbs)), f.unit);
  double generated = 0;
  for (std::size_t k = 0; k < axes.size(); ++k)
    if (!limb[k]) generated += axes[k].length();
  calibrate(f, generated);
  f.envelope = fit_envelope(tree, f.unit);
  f.age = fit_age(f);
  f.branches = tree.segments.size();
  f.nodes = tree.nodes.size();
  f.skeleton_nodes = tree.skeleton.size();
  f.layers = emit::layers(tree);
  return f;
}

}  // namespace lsys::extract
