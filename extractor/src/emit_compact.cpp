// compact_grammar(): the paper's Steps 7-11 written. The statistics of fit_compact (the
// tree's fork classes Y, K, N<k> and tips, see fork_class, and a few medians) become a handful
// of parametric productions that grow a tree of the same architecture:
//
//   axiom: R                              the root (layer 1)
//   R --> [side segments B] &(Lean) !(Width0) F(Length0) A(2, Width0)
//   A(i, w) : i < LeaderLayers --> <class c: side children B, main child A> : PLeader<c>
//   B(i, w) : i < Layers --> <class c: all children B; a tip: nothing> : PSide<c>[i - 1]
//
// A(i, w) and B(i, w) are nodes of layer i whose incoming segment has diameter w. The leader A
// follows the main children from the root to its end, in layer LeaderLayers. A leader node
// before it never ends: it forks with the class frequencies of the leader's nodes, constants
// that the compiler checks sum to 1. The leader grows straight along the measured leader's
// mean direction, each segment as long as the measured one reaches along it. A side node ends
// (a tip) or forks with the frequencies of the side nodes of its layer, tables by layer whose
// entries sum to 1 layer by layer, so that the expected number of branches per layer follows
// the measured tree. Derivation step i rewrites the nodes of layer i, so the derivation length
// is the number of layers and the nodes of the last one stay tips. The other statistics are
// defines (angles, divergences, the tropism's bend) and tables by layer (lengths and
// attenuations).
#include <cmath>
#include <map>
#include <optional>
#include <utility>

#include "emit_support.hpp"
#include "lsys/core/error.hpp"
#include "lsys/extractor/emit.hpp"

namespace lsys::extract {
namespace {

using emit::at;
using emit::bin;
using emit::define;
using emit::module;
using emit::num;
using emit::var;

using Frequencies = CompactStatistics::Frequencies;

constexpr int kDigits = 6;    // significant digits of fitted values
constexpr int kDecimals = 6;  // decimals of probabilities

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

std::vector<ast::Statement> frequency_defines(const CompactStatistics& f) {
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

std::vector<ast::Statement> angle_defines(const CompactStatistics& f) {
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

std::vector<ast::Statement> scalar_defines(const CompactStatistics& f) {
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

ast::Statement root_production(const CompactStatistics& f) {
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
std::size_t expected_steps(const CompactStatistics& f) {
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

Grammar compact_grammar(const CompactStatistics& f, const Provenance& from) {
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
      std::move(st),
      emit::Figures{f.branches, f.layers, f.nodes, f.skeleton_nodes, expected_steps(f)}, from,
      "compact",
      {"grows a tree of the measured architecture from fitted statistics (Steps 7-11)",
       "A: leader nodes, which reach the last layer; B: side nodes, which may end",
       "derivation step i rewrites the nodes of layer i; growth units are expected F steps"});
}

Grammar compact_grammar(const Tree& tree, const Provenance& from) {
  return compact_grammar(fit_compact(tree), from);
}

}  // namespace lsys::extract
