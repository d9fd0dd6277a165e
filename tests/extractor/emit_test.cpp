// Exact mode's grammar regrows the measured skeleton (derived, drawn by the turtle and
// compared with the input); it compiles without a diagnostic and is a fixed point of the
// printer. compact_test.cpp tests compact mode's.
#include <string>

#include <doctest/doctest.h>

#include "lsys/skeleton/compare.hpp"
#include "trees.hpp"

using namespace lsys;
using namespace lsys::extract;
using namespace lsys::test;

TEST_CASE("emit: exact grammar of a chain, literally") {
  // lsys::core::Up 1, then 1 along +Y. The first piece needs no rotation; the second, seen from the
  // frame H = Z, L = -X, U = -Y, lies along -U: a pitch down of 90 degrees.
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.1});
  add(t, add(t, 0, {0, 0, 1}, 0.1), {0, 1, 1}, 0.05);
  build_topology(t);
  const std::string text = lsys::extract::text(exact_grammar(t, kFrom));
  clean(text);
  CHECK(has(text, "\ndefine Kids = [1, 2, 2]\n"));
  CHECK(has(text, "\ndefine Pieces = [0, 0, 2]\n"));
  CHECK(has(text, "\ndefine Pitch = [0, 90]\n"));
  CHECK(has(text, "\ndefine Width = [0.2, 0.1]\n"));
  CHECK(has(text, "\ndefine Length = [1, 1]\n"));
  CHECK(test::derive_text(text) == "[+(0)&(0)!(0.2)F(1)+(0)&(90)!(0.1)F(1)]");

  // A lone root has no branch to write.
  Tree lone;
  lone.skeleton.push_back(SkeletonNode{});
  build_topology(lone);
  CHECK_THROWS_AS(exact_grammar(lone, kFrom), lsys::core::InputError);
  CHECK_THROWS_AS(compact_grammar(lone, kFrom), lsys::core::InputError);
}

TEST_CASE("emit: exact grammar regrows a curved, branching skeleton") {
  const Tree t = curved_tree();
  REQUIRE(t.nodes.size() == 11);
  CHECK(forks_of_class(t, 2) == 3);
  CHECK(forks_of_class(t, 3) == 1);
  CHECK(t.skeleton[t.segments[3].path.back()].position.z() <  // the drooping arm ends low
        t.skeleton[t.segments[3].path.front()].position.z() - 0.2);
  const Grammar g = exact_grammar(t, kFrom);
  const std::string text = lsys::extract::text(g);
  const ir::Program p = clean(text);
  CHECK(g.layers == 5);
  CHECK(p.derivation_length == 5);
  CHECK(g.productions == 5);
  CHECK(has(text,
            "# lsys extract, exact mode: tree-01.xyz (1234 points)\n"
            "# options: slicing geodesic, interval 0.03\n"));
  CHECK(has(text, "# root at (1.5, -2, 0.3) in the working frame"));
  CHECK(has(text, "# Table 4: branches 10, layers 5, nodes 11, growth units 66, productions 5\n"));

  const geom::Geometry drawn = regrow(p, p.derivation_length);
  CHECK(drawn.segments.size() == t.skeleton.size() - 1);  // one F per skeleton edge
  const skeleton::Comparison c =
      skeleton::compare(as_skeleton(t), turtle::skeleton_of(drawn), 0.005);
  CHECK(c.recall >= 0.99);
  CHECK(c.precision >= 0.99);
  CHECK(c.fork_recall == 1);
  CHECK(c.truth_forks == 4);
  CHECK(c.hausdorff < 1e-5);
  REQUIRE(c.radius_median.has_value());
  CHECK(*c.radius_median < 1e-6);

  // Step i draws the segments of layer i.
  for (std::uint32_t steps = 1; steps <= 4; ++steps) {
    std::size_t pieces = 0;
    for (const Segment& s : t.segments)
      if (s.layer <= static_cast<int>(steps)) pieces += s.path.size() - 1;
    CHECK(regrow(p, steps).segments.size() == pieces);
  }
}

TEST_CASE("emit: exact grammar of a tree that forks at its root") {
  Tree t;
  t.skeleton.push_back(SkeletonNode{0, -1, {0, 0, 0}, 0.1});
  arm(t, 0, {1, 0, 1}, {0, 1, 0}, 5, 6, 0.1, 0.05, 0.04);
  arm(t, 0, {-1, 0.5, 1}, {0, 1, 0}, -5, 6, 0.1, 0.05, 0.04);
  build_topology(t);
  const std::string text = lsys::extract::text(exact_grammar(t, kFrom));
  CHECK(has(text, "axiom: !(0.2) F(0) N(0)"));
  const ir::Program p = clean(text);
  const skeleton::Comparison c =
      skeleton::compare(as_skeleton(t), turtle::skeleton_of(regrow(p, p.derivation_length)), 0.005);
  CHECK(c.recall >= 0.99);
  CHECK(c.precision >= 0.99);
  CHECK(c.truth_forks == 1);
  CHECK(c.fork_recall == 1);
  clean(lsys::extract::text(compact_grammar(t, kFrom)));
}

TEST_CASE("emit: exact grammar of the paper's tree") {
  const Tree t = paper_tree();
  const std::string exact = lsys::extract::text(exact_grammar(t, kFrom));
  clean(exact);
  CHECK(has(exact, "# Table 4: branches 11, layers 5, nodes 12, growth units 12, productions 5"));
  CHECK(has(exact, "\nderivation length: Layers\n"));
}
