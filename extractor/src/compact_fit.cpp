// fit_compact(): the statistics of compact mode (the paper's Steps 7-11; emit_compact.cpp
// writes them). At every fork the main child is the one that carries the most branch length
// (then the straightest), and the leader follows the main children from the root to its end.
// Fitted, each a median: the fork classes' frequencies of the leader's nodes and of the side
// nodes by layer, the angle of the main and of the side children from the parent's end
// direction per class, the divergence (roll) between the side branches of successive forks on
// an axis, the segment lengths per layer (the leader's own, along its mean direction; the
// other main children's; the side children's), the radius attenuation per layer (at most 1),
// and a tropism toward -Z that bends the heading after each segment as the segments bend.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include <Eigen/Geometry>

#include "emit_support.hpp"
#include "lsys/core/error.hpp"
#include "lsys/extractor/emit.hpp"

namespace lsys::extract {
namespace {

using Frequencies = CompactStatistics::Frequencies;
constexpr double kGolden = CompactStatistics::kGolden;

constexpr int kDigits = 6;  // significant digits of fitted values
// A segment's end direction: over its last quarter, past the bends of its start.
constexpr double kEndRun = 0.75;
// A direction from a vector shorter than this (the leader's reach, a segment's end) is none.
constexpr double kNoLength = 1e-12;
// A side child nearly along the axis (its part across shorter than this) has no roll.
constexpr double kNoRoll = 1e-9;

double degrees(double radians) {
  return radians * 180 / M_PI;
}

double angle(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return degrees(std::acos(std::clamp(a.normalized().dot(b.normalized()), -1.0, 1.0)));
}

// The statistics are medians: on a real scan's skeleton a few short, noisy segments (a
// fork's stub, a radius fitted on leaves) would pull a mean far from the typical value.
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

// The geometry of the measured tree that the fit reads.
class Shape {
 public:
  explicit Shape(const Tree& tree) : tree_(tree), main_(tree.nodes.size(), 0) {
    std::vector<double> carried(tree.nodes.size(), 0);
    for (std::size_t k = tree.nodes.size(); k-- > 1;) {
      carried[k] += tree.segments[k - 1].length;
      carried[static_cast<std::size_t>(tree.nodes[k].parent)] += carried[k];
    }
    for (std::size_t k = 0; k < tree.nodes.size(); ++k) main_[k] = pick_main(k, carried);
    leader_.assign(tree.nodes.size(), false);
    Eigen::Vector3d reach = Eigen::Vector3d::Zero();
    for (std::size_t k = 0;; k = main_[k]) {
      leader_[k] = true;
      if (k > 0) reach += tree.segments[k - 1].length * chord(k);
      if (tree.nodes[k].children.empty()) break;
    }
    leader_direction_ =
        reach.norm() > kNoLength ? Eigen::Vector3d(reach.normalized()) : Eigen::Vector3d::UnitZ();
  }

  // The direction the parent segment ends in at node k (+Z at the root): its last quarter.
  Eigen::Vector3d axis(std::size_t k) const {
    if (k == 0) return Eigen::Vector3d::UnitZ();
    const Segment& s = tree_.segments[k - 1];
    std::size_t m = 0;
    for (double run = 0; m + 2 < s.path.size() && run < kEndRun * s.length; ++m)
      run += (position(s.path[m + 1]) - position(s.path[m])).norm();
    Eigen::Vector3d d = position(s.path.back()) - position(s.path[m]);
    return d.norm() > kNoLength ? Eigen::Vector3d(d.normalized()) : chord(k);
  }
  // The chord direction of the segment that ends at node c.
  Eigen::Vector3d chord(std::size_t c) const { return tree_.segments[c - 1].frame.col(0); }
  std::size_t main_child(std::size_t k) const { return main_[k]; }
  bool leader(std::size_t k) const { return leader_[k]; }
  const Eigen::Vector3d& leader_direction() const { return leader_direction_; }
  // The first child of k that is not its main child.
  std::size_t first_side(std::size_t k) const {
    for (std::size_t c : tree_.nodes[k].children)
      if (c != main_[k]) return c;
    return main_[k];
  }

 private:
  const Eigen::Vector3d& position(std::size_t skeleton) const {
    return tree_.skeleton[skeleton].position;
  }
  std::size_t pick_main(std::size_t k, const std::vector<double>& carried) const {
    std::size_t best = 0;
    double best_angle = 0;
    for (std::size_t c : tree_.nodes[k].children) {
      const double a = angle(chord(c), axis(k));
      if (best == 0 || carried[c] > carried[best] ||
          (carried[c] == carried[best] && a < best_angle)) {
        best = c;
        best_angle = a;
      }
    }
    return best;
  }

  const Tree& tree_;
  std::vector<std::size_t> main_;
  std::vector<bool> leader_;
  Eigen::Vector3d leader_direction_;
};

void fit_classes(const Tree& tree, const Shape& shape, CompactStatistics& f) {
  f.side_by_layer.resize(static_cast<std::size_t>(f.layers - 1));
  for (std::size_t n = 1; n < tree.nodes.size(); ++n) {
    const TopoNode& node = tree.nodes[n];
    if (node.layer == f.layers) continue;
    if (shape.leader(n)) {
      if (node.children.empty()) continue;  // the leader's end
      ++f.leader[node.children.size()];
    } else {
      ++f.side[node.children.size()];
      ++f.side_by_layer[static_cast<std::size_t>(node.layer - 1)][node.children.size()];
    }
  }
}

void fit_angles(const Tree& tree, const Shape& shape, CompactStatistics& f) {
  std::map<std::size_t, Median> main, side;
  for (std::size_t k = 1; k < tree.nodes.size(); ++k) {
    const std::size_t n = tree.nodes[k].children.size();
    for (std::size_t c : tree.nodes[k].children)
      (c == shape.main_child(k) ? main : side)[n].add(angle(shape.chord(c), shape.axis(k)));
  }
  for (const auto& [n, m] : main) f.main_angle[n] = emit::significant(m.value(0), kDigits);
  for (const auto& [n, m] : side) f.side_angle[n] = emit::significant(m.value(0), kDigits);
  Median root_side;
  for (std::size_t c : tree.nodes[0].children)
    if (c != shape.main_child(0)) root_side.add(angle(shape.chord(c), Eigen::Vector3d::UnitZ()));
  f.root_side = emit::significant(root_side.value(0), kDigits);
}

// The median |roll| about the axis between the first side child of a fork and the first side
// child of the fork before it, where that fork's main child leads to this one: on the leader,
// and on the other axes (a tree's trunk and its laterals often differ: spiral and planar).
// Either, when it has no such pair of forks, takes the other's value.
void fit_divergence(const Tree& tree, const Shape& shape, CompactStatistics& f) {
  Median leader, side;
  for (std::size_t n = 1; n < tree.nodes.size(); ++n) {
    const auto p = static_cast<std::size_t>(tree.nodes[n].parent);
    if (tree.nodes[n].children.size() < 2 || tree.nodes[p].children.size() < 2 ||
        shape.main_child(p) != n)
      continue;
    const Eigen::Vector3d axis = shape.chord(n);
    Eigen::Vector3d a = shape.chord(shape.first_side(p)), b = shape.chord(shape.first_side(n));
    a -= a.dot(axis) * axis;
    b -= b.dot(axis) * axis;
    if (a.norm() > kNoRoll && b.norm() > kNoRoll)
      (shape.leader(n) ? leader : side)
          .add(std::abs(degrees(std::atan2(axis.dot(a.cross(b)), a.dot(b)))));
  }
  f.leader_divergence = emit::significant(leader.value(side.value(kGolden)), kDigits);
  f.divergence = emit::significant(side.value(leader.value(kGolden)), kDigits);
}

// By segment layer (entry i - 1 for layer i), what `value` gives for the leader's segment
// and the medians for the other main and for the side child segments (nothing: the segment
// does not count); a layer without any takes the median of all of its kind (the leader: of
// the main segments), `fallback` when there are none.
struct ByLayer {
  std::vector<double> leader, main, side;
};

template <class V>
ByLayer by_layer(const Tree& tree, const Shape& shape, int layers, double fallback, V value) {
  const auto n = static_cast<std::size_t>(layers - 1);
  std::vector<Median> leader(n), main(n), side(n);
  Median all_leader, all_main, all_side;
  for (const Segment& s : tree.segments) {
    const std::optional<double> v = value(s);
    if (!v) continue;
    const auto layer = static_cast<std::size_t>(s.layer - 1);
    if (shape.main_child(s.start) != s.end) {
      side[layer].add(*v), all_side.add(*v);
    } else if (shape.leader(s.end)) {
      leader[layer].add(*v), all_leader.add(*v);
    } else {
      main[layer].add(*v), all_main.add(*v);
    }
  }
  ByLayer out;
  const double any_main = all_main.value(all_leader.value(fallback));
  for (std::size_t i = 0; i < n; ++i) {
    out.leader.push_back(leader[i].value(main[i].value(any_main)));
    out.main.push_back(main[i].value(any_main));
    out.side.push_back(side[i].value(all_side.value(fallback)));
  }
  return out;
}

// The leader grows straight, along the direction from its first node to its last (the
// measured leader's mean direction, weighted by length), at Lean from the vertical; each of
// its segments is as long as the measured one reaches along that direction, so that it ends
// where the measured leader ends. On a real scan the leader wanders in the crown: the bends
// of its nodes compensate one another, while the same bends at every node of a grown leader,
// in directions that turn by the divergence, would compound into a lean.
double along_leader(const Shape& shape, const Segment& s, std::size_t c) {
  return std::max(0.0, s.length * shape.chord(c).dot(shape.leader_direction()));
}

// LengthMain[i - 1] / LengthSide[i - 1]: the median length of the main / side child
// segments of layer i. Lengths by layer, not ratios to the parent's: on a real scan's
// skeleton a fork's stub makes a short parent and a ratio above 1, and ratios compound over
// the layers.
void fit_lengths(const Tree& tree, const Shape& shape, CompactStatistics& f) {
  const ByLayer l = by_layer(tree, shape, f.layers, 0,
                             [](const Segment& s) { return std::optional<double>(s.length); });
  auto digits = [](const std::vector<double>& v) {
    std::vector<double> out;
    for (double x : v) out.push_back(emit::significant(x, kDigits));
    return out;
  };
  f.length_leader = digits(l.leader);
  for (std::size_t c = 1; c < tree.nodes.size(); ++c) {
    const Segment& s = tree.segments[c - 1];
    if (shape.leader(c))
      f.length_leader[static_cast<std::size_t>(s.layer - 1)] =
          emit::significant(along_leader(shape, s, c), kDigits);
  }
  f.length_main = digits(l.main);
  f.length_side = digits(l.side);
}

// AttMain[i - 1] / AttSide[i - 1]: the median attenuation of the main / side child segments
// of layer i (1 for layer 1, the first segments), at most 1: a branch is no thicker than what
// carries it, and a product of factors above 1 over many layers would swell the tree.
void fit_attenuation(const Tree& tree, const Shape& shape, CompactStatistics& f) {
  const ByLayer a = by_layer(tree, shape, f.layers, 1, [](const Segment& s) {
    return s.start == 0 ? std::nullopt : std::optional<double>(s.attenuation);
  });
  for (std::size_t i = 0; i < a.main.size(); ++i) {
    f.att_leader.push_back(i ? emit::significant(std::min(1.0, a.leader[i]), kDigits) : 1);
    f.att_main.push_back(i ? emit::significant(std::min(1.0, a.main[i]), kDigits) : 1);
    f.att_side.push_back(i ? emit::significant(std::min(1.0, a.side[i]), kDigits) : 1);
  }
}

// Tropism toward T = -Z: the turtle turns the heading H by e |H x T| after each F; a
// segment turns from its chord to its end direction. e by least squares over the segments.
void fit_bend(const Tree& tree, const Shape& shape, CompactStatistics& f) {
  const Eigen::Vector3d down(0, 0, -1);
  double wt = 0, ww = 0;
  for (std::size_t c = 1; c < tree.nodes.size(); ++c) {
    const Eigen::Vector3d h = shape.chord(c);
    const double w = h.cross(down).norm();
    const double turn = (angle(h, down) - angle(shape.axis(c), down)) * M_PI / 180;
    wt += w * turn;
    ww += w * w;
  }
  f.bend = emit::significant(ww > 0 ? wt / ww : 0, kDigits);
}

}  // namespace

CompactStatistics fit_compact(const Tree& tree) {
  if (tree.segments.empty()) throw core::InputError("the tree has no branch to write a grammar of");
  const Shape shape(tree);
  CompactStatistics f;
  f.layers = emit::layers(tree);
  for (std::size_t k = 0; shape.leader(k); k = shape.main_child(k)) {
    f.leader_layers = tree.nodes[k].layer;
    if (tree.nodes[k].children.empty()) break;
  }
  f.root_children = tree.nodes[0].children.size();
  const std::size_t trunk = shape.main_child(0);
  f.length0 = emit::significant(along_leader(shape, tree.segments[trunk - 1], trunk), kDigits);
  f.lean = emit::significant(angle(shape.leader_direction(), Eigen::Vector3d::UnitZ()), kDigits);
  f.width0 = emit::significant(2 * tree.segments[trunk - 1].radius, kDigits);
  fit_classes(tree, shape, f);
  fit_angles(tree, shape, f);
  fit_divergence(tree, shape, f);
  fit_lengths(tree, shape, f);
  fit_attenuation(tree, shape, f);
  fit_bend(tree, shape, f);
  f.branches = tree.segments.size();
  f.nodes = tree.nodes.size();
  f.skeleton_nodes = tree.skeleton.size();
  return f;
}

}  // namespace lsys::extract
