// Trees built by hand for the emitter tests, and what the tests do with a grammar: compile it
// clean, regrow it, measure what grew.
#pragma once

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <Eigen/Geometry>

#include "lsys/compiler/compile.hpp"
#include "lsys/compiler/printer.hpp"
#include "lsys/extractor/emit.hpp"
#include "lsys/extractor/tree.hpp"
#include "lsys/grow/grow.hpp"
#include "lsys/turtle/skeleton.hpp"
#include "support.hpp"

namespace lsys::test {

using Eigen::Vector3d;
using extract::Provenance;
using extract::TopoNode;
using extract::Tree;
using lsys::core::SkeletonNode;

inline std::size_t add(Tree& t, std::size_t parent, const Vector3d& p, double r) {
  SkeletonNode n;
  n.id = static_cast<std::int64_t>(t.skeleton.size());
  n.position = p;
  n.radius = r;
  n.parent = static_cast<std::int64_t>(parent);
  t.skeleton.push_back(n);
  return t.skeleton.size() - 1;
}

// A curved path from node `from`: `pieces` edges of `step`, starting along `dir` and turning
// by `bend` degrees per edge around `axis`, the radius going from r0 to r1. Returns its end.
inline std::size_t arm(Tree& t, std::size_t from, Vector3d dir, const Vector3d& axis, double bend,
                       int pieces, double step, double r0, double r1) {
  const Eigen::AngleAxisd turn(bend * M_PI / 180, axis.normalized());
  dir.normalize();
  std::size_t k = from;
  for (int i = 1; i <= pieces; ++i) {
    const double r = r0 + (r1 - r0) * i / pieces;
    k = add(t, k, t.skeleton[k].position + step * dir, r);
    dir = turn * dir;
  }
  return k;
}

// Five layers from a root away from the origin: a curved trunk, a Y fork with a horizontal
// arm and a leader, which ends in a K fork: a drooping arm, and two arms ending in Y forks.
inline Tree curved_tree() {
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {1.5, -2, 0.3}, 0.1});
  const std::size_t a = arm(t, 0, {0, 0, 1}, {1, 0, 0}, 1, 10, 0.1, 0.1, 0.08);
  arm(t, a, {1, 0, 0}, {0, 0, 1}, 2, 8, 0.1, 0.03, 0.02);  // horizontal, curving sideways
  const std::size_t b = arm(t, a, {0.2, 0.1, 1}, {0, 1, 0}, 1.5, 8, 0.1, 0.07, 0.06);
  arm(t, b, {-1, 0, 0.2}, {0, -1, 0}, 8, 10, 0.08, 0.03, 0.015);  // drooping
  const std::size_t c = arm(t, b, {0, 0, 1}, {1, 0, 0}, 1, 6, 0.1, 0.05, 0.04);
  arm(t, c, {0.5, 0.5, 1}, {1, -1, 0}, 3, 5, 0.06, 0.03, 0.02);
  arm(t, c, {-0.5, -0.3, 1}, {0, 1, 0}, 4, 5, 0.06, 0.03, 0.02);
  const std::size_t d = arm(t, b, {0.3, -1, 0.5}, {1, 0, 0}, 3, 6, 0.07, 0.04, 0.03);
  arm(t, d, {0.5, -1, 0.2}, {0, 0, 1}, 2, 4, 0.05, 0.02, 0.015);
  arm(t, d, {0, -1, 1}, {1, 0, 0}, -2, 4, 0.05, 0.02, 0.015);
  extract::build_topology(t);
  return t;
}

// A unit vector at `angle` degrees from d, at azimuth `azimuth` degrees around it.
inline Vector3d around(const Vector3d& d, double angle, double azimuth) {
  Vector3d p = d.cross(Vector3d::UnitZ());
  if (p.norm() < 1e-6) p = d.cross(Vector3d::UnitX());
  p = Eigen::AngleAxisd(azimuth * M_PI / 180, d) * p.normalized();
  const double a = angle * M_PI / 180;
  return (std::cos(a) * d + std::sin(a) * p).normalized();
}

// A regular tree of 7 layers: the leader forks at every layer, as a K on layers 3 and 6 and
// as a Y elsewhere; every other side branch forks in turn, the others end.
struct Generator {
  Tree tree;
  int count = 0;

  void grow(std::size_t from, const Vector3d& dir, double length, double radius, int layer,
            bool fork) {
    const std::size_t end =
        arm(tree, from, dir, {dir.y(), -dir.x(), 0}, 2, 4, length / 4, radius, radius * 0.9);
    if (layer == 7 || !fork) return;
    const int k = layer % 3 == 0 ? 3 : 2;
    for (int j = 1; j < k; ++j) {
      const double azimuth = 137.5 * count + 360.0 * j / k;
      grow(end, around(dir, 40, azimuth), length * 0.7, radius * 0.6, layer + 1, ++count % 2);
    }
    grow(end, around(dir, 10, 137.5 * count), length * 0.85, radius * 0.8, layer + 1, true);
  }
};

inline Tree generated_tree() {
  Generator g;
  g.tree.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.2});
  g.grow(0, {0, 0, 1}, 2, 0.2, 2, true);
  extract::build_topology(g.tree);
  return g.tree;
}

// The tree of the paper's figures: a trunk forking in three at N2.1, joints at N3.1 and N4.3.
inline Tree paper_tree() {
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.5});
  const std::size_t n21 = add(t, add(t, 0, {0, 0, 2}, 0.45), {0, 0, 4}, 0.4);
  const std::size_t n31 = add(t, n21, {-3, 0, 8}, 0.3);
  t.joints.push_back(n31);
  add(t, n21, {0, 0, 6}, 0.2);
  const std::size_t n33 = add(t, n21, {3, 0, 8}, 0.25);
  const std::size_t n41 = add(t, n31, {-3, 0, 10}, 0.2);
  add(t, n33, {7, 0, 8}, 0.1);
  const std::size_t n43 = add(t, n33, {3, 0, 11}, 0.2);
  t.joints.push_back(n43);
  for (const Vector3d& p : {Vector3d(-6, 0, 14), Vector3d(-3, 0, 12), Vector3d(0, 0, 14)})
    add(t, n41, p, 0.1);
  add(t, n43, {3, 0, 12}, 0.1);
  extract::build_topology(t);
  return t;
}

inline const Provenance kFrom{"tree-01.xyz", 1234, {"slicing geodesic", "interval 0.03"}};

// Compiles with no diagnostic at all, and is a fixed point of the printer.
inline ir::Program clean(const std::string& text) {
  Compilation c = compile_source("grammar.lsys", text);
  INFO(diagnostics_text(c));
  CHECK(c.diagnostics.all().empty());
  REQUIRE(c.program.has_value());
  ParsedSource again = parse_source("grammar.lsys", text);
  CHECK(again.diagnostics.all().empty());
  CHECK(print(again.file, again.names) == text);
  return std::move(*c.program);
}

inline geom::Geometry regrow(const ir::Program& p, std::uint32_t steps) {
  grow::Options o;
  o.derive.steps = steps;
  o.derive.seed = p.seed;
  o.derive.threads = 1;
  return grow::grow(p, o).geometry;
}

// The measured skeleton, moved so that its root is at the origin.
inline lsys::core::Skeleton as_skeleton(const Tree& t) {
  lsys::core::Skeleton s{t.skeleton};
  for (SkeletonNode& n : s.nodes) n.position -= t.skeleton[0].position;
  return s;
}

// The topology of what the turtle drew.
inline Tree topology_of(const geom::Geometry& g) {
  Tree t;
  t.skeleton = turtle::skeleton_of(g).nodes;
  extract::build_topology(t);
  return t;
}

inline std::size_t forks_of_class(const Tree& t, std::size_t children) {
  return static_cast<std::size_t>(
      std::count_if(t.nodes.begin(), t.nodes.end(),
                    [&](const TopoNode& n) { return n.children.size() == children; }));
}

inline double height(const Tree& t) {
  double top = 0;
  for (const SkeletonNode& n : t.skeleton)
    top = std::max(top, n.position.z() - t.skeleton[0].position.z());
  return top;
}

inline bool has(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

}  // namespace lsys::test
