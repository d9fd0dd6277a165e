// exact_grammar(): an L-system that regrows the measured skeleton piece by piece. Nodes are
// numbered as in Tree::nodes (breadth first, so the children of a node are consecutive and
// node c ends segment c − 1); a piece is one skeleton edge. The grammar is
//
//   axiom: N(0)                                the root (after !(w) F(0) when it is a fork,
//                                              so that its segments share a parent step)
//   N(k) --> C(Kids[k], Kids[k + 1])           node k sprouts its children
//   decomposition:
//   C(c, e) : c < e --> [ P(Pieces[c], Pieces[c + 1]) N(c) ] C(c + 1, e)
//   C(c, e) : c >= e -->
//   P(i, e) : i < e --> +(Turn[i]) &(Pitch[i]) !(Width[i]) F(Length[i]) P(i + 1, e)
//   P(i, e) : i >= e -->
//
// so derivation step i draws the segments that start in layer i, and the derivation length
// is the number of layers (the last step retires the tips). The turn and pitch of a piece are
// relative to the turtle's frame, which the emitter follows with the turtle's own frame code
// (lsys/turtle/frame.hpp), module by module in the order the turtle reads them.
// Values are rounded to 1e-6 (degrees, the cloud's units); each piece is aimed at its
// measured end from where the rounded turtle stands, so rounding does not add up. A width is
// the diameter at the piece's end node, which is where lsys::scan::truth_skeleton puts it.
#include <cmath>

#include <Eigen/Geometry>

#include "emit_support.hpp"
#include "follow.hpp"
#include "lsys/core/error.hpp"
#include "lsys/extractor/emit.hpp"

namespace lsys::extract {
namespace {

using emit::at;
using emit::bin;
using emit::module;
using emit::num;
using emit::var;

constexpr int kDecimals = 6;

// The per-piece tables, indexed by piece.
struct Pieces {
  std::vector<double> turn, pitch, width, length;
  explicit Pieces(std::size_t n) : turn(n, 0), pitch(n, 0), width(n, 0), length(n, 0) {}
};

class Regrowth {
 public:
  Regrowth(const Tree& tree, const std::vector<std::size_t>& first_piece)
      : tree_(tree),
        first_(first_piece),
        root_(tree.skeleton[0].position),
        pieces_(first_piece.back()) {}

  // The turtle after the axiom, then every node depth first, as the derived string runs.
  Pieces run() {
    Turtle t;
    if (root_fork()) {
      t.orthonormalize();  // !(w)
      t.forward(0);
    }
    grow(0, t);
    return std::move(pieces_);
  }

  bool root_fork() const { return tree_.nodes[0].children.size() >= 2; }

 private:
  void grow(std::size_t k, Turtle t) {
    for (std::size_t c : tree_.nodes[k].children) {
      Turtle inner = t;  // '[' keeps t and orthonormalises the frame
      inner.orthonormalize();
      draw(c, inner);
      grow(c, inner);
      t.orthonormalize();  // ']' brings t back, orthonormalised
    }
  }

  // The pieces of the segment that ends at node c, each aimed at its end node.
  void draw(std::size_t c, Turtle& t) {
    const std::vector<std::size_t>& path = tree_.segments[c - 1].path;
    for (std::size_t m = 1; m < path.size(); ++m) {
      const std::size_t i = first_[c] + m - 1;
      const core::SkeletonNode& end = tree_.skeleton[path[m]];
      const Eigen::Vector3d d = end.position - root_ - t.position;
      const double x = d.dot(t.frame.heading), y = d.dot(t.frame.left), z = d.dot(t.frame.up);
      if (d.norm() > 1e-12) {
        pieces_.turn[i] = emit::fixed(std::atan2(y, x) * 180 / M_PI, kDecimals);
        pieces_.pitch[i] = emit::fixed(std::atan2(-z, std::hypot(x, y)) * 180 / M_PI, kDecimals);
      }
      t.turn(pieces_.turn[i]);
      t.pitch_down(pieces_.pitch[i]);
      pieces_.width[i] = emit::fixed(2 * end.radius, kDecimals);
      t.orthonormalize();  // !(w)
      pieces_.length[i] = emit::fixed(d.norm(), kDecimals);
      t.forward(pieces_.length[i]);
    }
  }

  const Tree& tree_;
  const std::vector<std::size_t>& first_;
  Eigen::Vector3d root_;
  Pieces pieces_;
};

// Kids[k]: the first child of node k (its children are Kids[k] .. Kids[k + 1] − 1).
std::vector<std::size_t> first_children(const Tree& tree) {
  std::vector<std::size_t> kids{1};
  for (const TopoNode& n : tree.nodes) kids.push_back(kids.back() + n.children.size());
  return kids;
}

// Pieces[c]: the first piece of the segment that ends at node c (none ends at the root).
std::vector<std::size_t> first_pieces(const Tree& tree) {
  std::vector<std::size_t> first{0, 0};
  for (const Segment& s : tree.segments) first.push_back(first.back() + s.path.size() - 1);
  return first;
}

std::vector<double> as_doubles(const std::vector<std::size_t>& v) {
  return std::vector<double>(v.begin(), v.end());
}

// Passes enough for the most children and the longest path of one step.
std::size_t depth(const Tree& tree) {
  std::size_t children = 0, pieces = 0;
  for (const TopoNode& n : tree.nodes) children = std::max(children, n.children.size());
  for (const Segment& s : tree.segments) pieces = std::max(pieces, s.path.size() - 1);
  return children + pieces + 2;
}

ast::Expr next(const std::string& name) {
  return bin("+", var(name), num(1));
}

std::vector<ast::Statement> productions(const Tree& tree) {
  using emit::commented_above;
  using emit::pattern;
  using emit::production;
  using emit::statement;
  const ast::Expr c = var("c"), e = var("e"), i = var("i");
  std::vector<ast::Statement> out;
  out.push_back(
      commented_above(production(pattern("N", {"k"}), std::nullopt,
                                 {module("C", {at("Kids", var("k")), at("Kids", next("k"))})}),
                      "node k sprouts its children (a tip none)"));
  out.push_back(statement(ast::SectionStart{ast::Section::Decomposition}));
  out.push_back(statement(ast::MaximumDepth{num(static_cast<double>(depth(tree)))},
                          "passes for the most children and the longest path"));
  out.push_back(commented_above(
      production(pattern("C", {"c", "e"}), bin("<", c, e),
                 {module("["), module("P", {at("Pieces", c), at("Pieces", next("c"))}),
                  module("N", {c}), module("]"), module("C", {next("c"), e})}),
      "child c: the pieces of its segment, then the node"));
  out.push_back(
      commented_above(production(pattern("C", {"c", "e"}), bin(">=", c, e), {}), "no child left"));
  out.push_back(
      commented_above(production(pattern("P", {"i", "e"}), bin("<", i, e),
                                 {module("+", {at("Turn", i)}), module("&", {at("Pitch", i)}),
                                  module("!", {at("Width", i)}), module("F", {at("Length", i)}),
                                  module("P", {next("i"), e})}),
                      "piece i: turn, pitch, width, step"));
  out.push_back(
      commented_above(production(pattern("P", {"i", "e"}), bin(">=", i, e), {}), "no piece left"));
  return out;
}

}  // namespace

Grammar exact_grammar(const Tree& tree, const Provenance& from) {
  if (tree.segments.empty()) throw core::InputError("the tree has no branch to write a grammar of");
  const std::vector<std::size_t> kids = first_children(tree), first = first_pieces(tree);
  Regrowth regrowth(tree, first);
  const Pieces p = regrowth.run();
  const int layers = emit::layers(tree);

  std::vector<ast::Statement> st;
  st.push_back(emit::statement(ast::LsystemName{emit::lsystem_name(from.source)}));
  std::vector<ast::Module> axiom;
  if (regrowth.root_fork()) {
    axiom.push_back(module("!", {num(emit::fixed(2 * tree.skeleton[0].radius, kDecimals))}));
    axiom.push_back(module("F", {num(0)}));
  }
  axiom.push_back(module("N", {num(0)}));
  emit::append(st, {emit::define("Layers", layers, "topological layers: one derivation step each"),
                    emit::statement(ast::DerivationLength{var("Layers")}),
                    emit::statement(ast::Axiom{axiom}, "the root, node N1.1")});
  emit::append(st,
               {emit::table("Kids", as_doubles(kids),
                            "Kids[k]: first child of node k; its children run to Kids[k + 1] - 1"),
                emit::table("Pieces", as_doubles(first),
                            "Pieces[c]: first piece of the segment that ends at node c"),
                emit::table("Turn", p.turn, "Turn[i]: turn of piece i around U (degrees)"),
                emit::table("Pitch", p.pitch, "Pitch[i]: pitch down of piece i (degrees)"),
                emit::table("Width", p.width, "Width[i]: diameter at the end of piece i"),
                emit::table("Length", p.length, "Length[i]: length of piece i")});
  emit::append(st, productions(tree));

  const Eigen::Vector3d root = tree.skeleton[0].position;
  const std::size_t steps = first.back() + (regrowth.root_fork() ? 1 : 0);
  return emit::finish(
      std::move(st), emit::measured_figures(tree, steps), from, "exact",
      {"regrows the measured skeleton: derivation step i draws the segments of layer i",
       fmt::format("root at ({}, {}, {}) in the working frame (Z up); the tree grows from the "
                   "origin",
                   root.x(), root.y(), root.z()),
       "values rounded to 1e-6 (angles in degrees, lengths in the cloud's units)"});
}

}  // namespace lsys::extract
