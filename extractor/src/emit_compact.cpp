// compact_grammar(): the paper's Steps 7-11. The tree is reduced to its fork classes (Y, K,
// N<k>, tips; see fork_class) and a few fitted statistics, and written as a handful of
// parametric productions that grow a tree of the same architecture:
//
//   axiom: R                              the root (layer 1)
//   R --> [side segments B] &(Lean) !(Width0) F(Length0) A(2, Width0)
//   A(i, w) : i < LeaderLayers --> <class c: side children B, main child A> : PLeader<c>
//   B(i, w) : i < Layers --> <class c: all children B; a tip: nothing> : PSide<c>[i - 1]
//
// A(i, w) and B(i, w) are nodes of layer i whose incoming segment has diameter w. At every fork
// the main child is the one that carries the most branch length (then the straightest), and
// the leader A follows the main children from the root to its end, in layer LeaderLayers. A
// leader node before it never ends: it forks with the class frequencies of the leader's nodes,
// constants that the compiler checks sum to 1. The leader grows straight along the measured
// leader's mean direction, each segment as long as the measured one reaches along it (see
// along_leader). A side node ends (a tip) or forks with the frequencies of the side nodes of
// its layer, tables by layer whose entries sum to 1 layer by layer, so that the expected
// number of branches per layer follows the measured tree. Derivation step i rewrites the nodes
// of layer i, so the derivation length is the number of layers and the nodes of the last one
// stay tips. Also fitted, each a define and each a median: the angle of the main and of the
// side children from the parent's end direction per class, the divergence (roll) between the
// side branches of successive forks on an axis, the segment lengths per layer (the leader's
// own, the other main children's, the side children's), the radius attenuation per layer (at
// most 1), and a tropism toward -Z that bends the heading after each segment as the segments
// bend.
#include <algorithm>
#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include <Eigen/Geometry>

#include "emit_support.hpp"
#include "lsys/extractor/emit.hpp"
#include "lsys/core/error.hpp"

namespace lsys::extract {
namespace {

using emit::at;
using emit::bin;
using emit::define;
using emit::module;
using emit::num;
using emit::var;

constexpr int kDigits = 6;         // significant digits of fitted values
constexpr int kDecimals = 6;       // decimals of probabilities
constexpr double kGolden = 137.5;  // divergence when no two forks follow on an axis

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
        reach.norm() > 1e-12 ? Eigen::Vector3d(reach.normalized()) : Eigen::Vector3d::UnitZ();
  }

  // The direction the parent segment ends in at node k (+Z at the root): its last quarter.
  Eigen::Vector3d axis(std::size_t k) const {
    if (k == 0) return Eigen::Vector3d::UnitZ();
    const Segment& s = tree_.segments[k - 1];
    std::size_t m = 0;
    for (double run = 0; m + 2 < s.path.size() && run < 0.75 * s.length; ++m)
      run += (position(s.path[m + 1]) - position(s.path[m])).norm();
    Eigen::Vector3d d = position(s.path.back()) - position(s.path[m]);
    return d.norm() > 1e-12 ? Eigen::Vector3d(d.normalized()) : chord(k);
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

// A fork class: how many children, and how often it occurs.
using Frequencies = std::map<std::size_t, std::size_t>;

struct Fit {
  int layers = 0, leader_layers = 0;  // leader_layers: the layer of the leader's last node
  std::size_t root_children = 0;
  double length0 = 0, width0 = 0, lean = 0, root_side = 0;
  double leader_divergence = kGolden, divergence = kGolden, bend = 0;
  std::map<std::size_t, double> main_angle, side_angle;         // by number of children
  Frequencies leader, side;                                     // over the layers before the last
  std::vector<Frequencies> side_by_layer;                       // by layer, from 1
  std::vector<double> length_leader, length_main, length_side;  // by segment layer, from 1
  std::vector<double> att_leader, att_main, att_side;           // by segment layer, from 1
};

void fit_classes(const Tree& tree, const Shape& shape, Fit& f) {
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

void fit_angles(const Tree& tree, const Shape& shape, Fit& f) {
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
void fit_divergence(const Tree& tree, const Shape& shape, Fit& f) {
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
    if (a.norm() > 1e-9 && b.norm() > 1e-9)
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
void fit_lengths(const Tree& tree, const Shape& shape, Fit& f) {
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
void fit_attenuation(const Tree& tree, const Shape& shape, Fit& f) {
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
void fit_bend(const Tree& tree, const Shape& shape, Fit& f) {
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

Fit fit(const Tree& tree) {
  const Shape shape(tree);
  Fit f;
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
  return f;
}

// The probabilities of the classes of `all` from `counts` (from `all` when `counts` is empty),
// rounded to kDecimals and summing to exactly 1: the most frequent takes what the others leave.
std::map<std::size_t, double> probabilities(const Frequencies& all, const Frequencies& counts) {
  const Frequencies& c = counts.empty() ? all : counts;
  std::size_t total = 0, largest = c.begin()->first;
  for (const auto& [k, n] : c) {
    total += n;
    if (n > c.at(largest)) largest = k;
  }
  std::map<std::size_t, double> p;
  double others = 0;
  for (const auto& entry : all) {
    const std::size_t k = entry.first;
    const double n = c.contains(k) ? static_cast<double>(c.at(k)) : 0;
    p[k] = emit::fixed(n / static_cast<double>(total), kDecimals);
    if (k != largest) others += p[k];
  }
  p[largest] = emit::fixed(1 - others, kDecimals);
  return p;
}
std::map<std::size_t, double> probabilities(const Frequencies& counts) {
  return probabilities(counts, counts);
}

// The mean number of children under `p`.
double mean_children(const std::map<std::size_t, double>& p) {
  double m = 0;
  for (const auto& [k, v] : p) m += static_cast<double>(k) * v;
  return m;
}

// A child in a successor: its module, the expressions of its layer and width, and the length
// of the segment to it.
struct Child {
  std::string module;
  ast::Expr layer, length, width;
};

ast::Module node(const Child& c) {
  return module(c.module, {c.layer, c.width});
}

// A fork of k children: k - 1 side children in brackets, rolled evenly around the axis, then
// the main child; a fork first rolls by the define `roll` (none: no roll).
std::vector<ast::Module> sprout(std::size_t k, const std::string& roll,
                                const std::string& main_angle, const std::string& side_angle,
                                const Child& main, const Child& side) {
  std::vector<ast::Module> out;
  if (k == 0) return out;
  if (!roll.empty() && k >= 2) out.push_back(module("/", {var(roll)}));
  for (std::size_t j = 1; j < k; ++j) {
    const double turn = 360.0 * static_cast<double>(j) / static_cast<double>(k);
    for (ast::Module m : {module("["), module("/", {num(emit::significant(turn, kDigits))}),
                          module("&", {var(side_angle)}), module("!", {side.width}),
                          module("F", {side.length}), node(side), module("]")})
      out.push_back(std::move(m));
  }
  if (!main_angle.empty()) out.push_back(module("&", {var(main_angle)}));
  for (ast::Module m : {module("!", {main.width}), module("F", {main.length}), node(main)})
    out.push_back(std::move(m));
  return out;
}

std::string class_name(std::size_t k) {
  return k == 0 ? "Tip" : fork_class(k);
}

// The child of a node A(i, w) or B(i, w) of layer i, main or side: the tables of the leader
// (the main child of A), of the other main children or of the side children.
Child child_of(const std::string& module_name, bool is_main) {
  const ast::Expr layer = bin("-", var("i"), num(1));
  const std::string kind = !is_main ? "Side" : module_name == "A" ? "Leader" : "Main";
  ast::Expr length = at("Length" + kind, layer);
  ast::Expr width = bin("*", var("w"), at("Att" + kind, layer));
  return Child{module_name, bin("+", var("i"), num(1)), length, width};
}

// What the production of class k does, for a node of `kind` (Leader or Side).
std::string description(const std::string& kind, std::size_t k) {
  const char* who = kind == "Leader" ? "a leader node" : "a side node";
  if (k == 0) return fmt::format("{} ends (a tip)", who);
  if (k == 1) return fmt::format("{} goes on through a joint (class I)", who);
  return fmt::format("{} forks as {} ({} children)", who, fork_class(k), k);
}

// The productions of node module `name` (A or B), one per class in `counts`; the leader's
// probabilities are defines, the side nodes' tables by layer.
std::vector<ast::Statement> node_productions(const std::string& name, const std::string& kind,
                                             const Frequencies& counts) {
  std::vector<ast::Statement> out;
  for (const auto& entry : counts) {
    const std::size_t k = entry.first;
    const std::string c = class_name(k);
    const Child main = child_of(name, true), side = child_of("B", false);
    std::optional<ast::Expr> probability;
    if (counts.size() > 1 && kind == "Leader") probability = var("P" + kind + c);
    if (counts.size() > 1 && kind == "Side")
      probability = at("P" + kind + c, bin("-", var("i"), num(1)));
    out.push_back(emit::commented_above(
        emit::production(emit::pattern(name, {"i", "w"}),
                         bin("<", var("i"), var(name == "A" ? "LeaderLayers" : "Layers")),
                         sprout(k, name == "A" ? "LeaderDivergence" : "Divergence",
                                name == "A" ? "" : "MainAngle" + c, "SideAngle" + c, main, side),
                         probability),
        description(kind, k)));
  }
  return out;
}

std::vector<ast::Statement> frequency_defines(const Fit& f) {
  std::vector<ast::Statement> out;
  if (f.leader.size() >= 2)
    for (const auto& [k, p] : probabilities(f.leader))
      out.push_back(define("PLeader" + class_name(k), p,
                           fmt::format("leader nodes: frequency of class {}", fork_class(k))));
  if (f.side.size() < 2) return out;
  std::map<std::size_t, std::vector<double>> tables;
  for (const Frequencies& layer : f.side_by_layer)
    for (const auto& [k, p] : probabilities(f.side, layer)) tables[k].push_back(p);
  for (const auto& [k, values] : tables)
    out.push_back(emit::table(
        "PSide" + class_name(k), values,
        fmt::format("PSide{}[i - 1]: frequency of class {} among the side nodes of layer i "
                    "(among all of them for a layer without any)",
                    class_name(k), fork_class(k))));
  return out;
}

std::vector<ast::Statement> angle_defines(const Fit& f) {
  std::vector<ast::Statement> out;
  Frequencies used = f.leader;
  for (const auto& [k, n] : f.side) used[k] += n;
  for (const auto& entry : used) {
    const std::size_t k = entry.first;
    if (k == 0) continue;
    const std::string c = class_name(k);
    const std::string what = k == 1 ? "I joints: the child" : c + " forks: the main child";
    if (f.side.contains(k))
      out.push_back(define("MainAngle" + c, f.main_angle.at(k),
                           what + " from its parent's end direction (degrees)"));
    if (k >= 2)
      out.push_back(define("SideAngle" + c, f.side_angle.at(k),
                           c + " forks: the side children from the same (degrees)"));
  }
  return out;
}

std::vector<ast::Statement> scalar_defines(const Fit& f) {
  std::vector<ast::Statement> out{
      define("Layers", f.layers, "topological layers n: the derivation length"),
      define("LeaderLayers", f.leader_layers, "the layer of the leader's last node"),
      define("Length0", f.length0,
             "length of the trunk, the root's main segment, along the leader"),
      define("Width0", f.width0, "diameter at the start of the trunk"),
      define("Lean", f.lean,
             "angle of the leader, which grows straight, from the vertical (degrees)")};
  if (f.root_children >= 2)
    out.push_back(define("RootSide", f.root_side,
                         "angle of the root's other segments from the vertical (degrees)"));
  out.push_back(define("LeaderDivergence", f.leader_divergence,
                       "roll between side branches of successive forks on the leader (degrees)"));
  out.push_back(define("Divergence", f.divergence, "the same on the other axes (degrees)"));
  out.push_back(define("Bend", f.bend, "tropism toward -Z after each segment (e, per radian)"));
  return out;
}

ast::Statement root_production(const Fit& f) {
  const Child main{"A", num(2), var("Length0"), var("Width0")};
  const Child side{"B", num(2), var("Length0"), var("Width0")};
  return emit::commented_above(
      emit::production(emit::pattern("R", {}), std::nullopt,
                       sprout(f.root_children, "", "Lean", "RootSide", main, side)),
      "the root sprouts the trunk (and any other first segments)");
}

// Expected F steps: one per segment. Layer by layer, a leader node has one leader child and
// its other children are side nodes; from layer 2 there is a leader node in every layer before
// the leader's last, so its frequencies are not empty there.
std::size_t expected_steps(const Fit& f) {
  double b = static_cast<double>(f.root_children) - 1, steps = 1 + b;
  for (int i = 2; i < f.layers; ++i) {
    const auto layer = static_cast<std::size_t>(i - 1);
    const double side =
        f.side.empty() ? 0 : mean_children(probabilities(f.side, f.side_by_layer[layer]));
    const bool leader = i < f.leader_layers;
    b = (leader ? mean_children(probabilities(f.leader)) - 1 : 0) + b * side;
    steps += (leader ? 1 : 0) + b;
  }
  return static_cast<std::size_t>(std::llround(steps));
}

}  // namespace

Grammar compact_grammar(const Tree& tree, const Provenance& from) {
  if (tree.segments.empty()) throw core::InputError("the tree has no branch to write a grammar of");
  const Fit f = fit(tree);
  std::vector<ast::Statement> st;
  st.push_back(emit::statement(ast::LsystemName{emit::lsystem_name(from.source)}));
  using emit::append;
  append(st, scalar_defines(f));
  append(st, angle_defines(f));
  append(st, frequency_defines(f));
  append(st,
         {emit::table("LengthLeader", f.length_leader,
                      "LengthLeader[i - 1]: how far the leader's segment of layer i reaches "
                      "along the leader"),
          emit::table("LengthMain", f.length_main,
                      "LengthMain[i - 1]: median length of the other main child segments of "
                      "layer i"),
          emit::table("LengthSide", f.length_side,
                      "LengthSide[i - 1]: the same for side child segments"),
          emit::table("AttLeader", f.att_leader,
                      "AttLeader[i - 1]: attenuation r / r(parent), at most 1, of the leader's "
                      "segment of layer i"),
          emit::table("AttMain", f.att_main,
                      "AttMain[i - 1]: median attenuation r / r(parent), at most 1, of main "
                      "child segments of layer i"),
          emit::table("AttSide", f.att_side, "AttSide[i - 1]: the same for side child segments")});
  append(st, {emit::statement(ast::Tropism{num(0), num(0), num(-1), var("Bend")}),
              emit::statement(ast::DerivationLength{var("Layers")}),
              emit::statement(ast::Axiom{{module("R")}})});
  append(st, {root_production(f)});
  append(st, node_productions("A", "Leader", f.leader));
  append(st, node_productions("B", "Side", f.side));
  return emit::finish(
      std::move(st), emit::measured_figures(tree, expected_steps(f)), from, "compact",
      {"grows a tree of the measured architecture from fitted statistics (Steps 7-11)",
       "A: leader nodes, which reach the last layer; B: side nodes, which may end",
       "derivation step i rewrites the nodes of layer i; growth units are expected F steps"});
}

}  // namespace lsys::extract
