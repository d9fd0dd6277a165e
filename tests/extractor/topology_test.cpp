// The topology of a skeleton (topological nodes, segments, layers, serials, parameters) and
// the paper's Tables 1-3 as written by write_tables. Expected values are derived by hand in
// the comments beside them.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <Eigen/LU>

#include "lsys/core/error.hpp"
#include "lsys/extractor/emit.hpp"
#include "lsys/extractor/tree.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace lsys::extract;
using Eigen::Vector3d;
using lsys::core::SkeletonNode;

namespace {

// Appends a skeleton node; returns its index.
std::size_t add(Tree& t, std::ptrdiff_t parent, const Vector3d& p, double r, bool joint = false) {
  SkeletonNode n;
  n.position = p;
  n.radius = r;
  n.parent = parent;
  n.id = static_cast<std::int64_t>(t.skeleton.size());
  if (joint) t.joints.push_back(t.skeleton.size());
  t.skeleton.push_back(n);
  return t.skeleton.size() - 1;
}

std::ptrdiff_t at(std::size_t k) {
  return static_cast<std::ptrdiff_t>(k);
}

// A stem of two 1 m edges along z, radius 0.1, then `arms` arms of two 0.5 m edges in the
// xy plane (directions spread evenly), radius 0.05 then 0.04.
Tree fork(int arms) {
  Tree t;
  add(t, -1, {0, 0, 0}, 0.1);
  add(t, 0, {0, 0, 1}, 0.1);
  const std::size_t f = add(t, 1, {0, 0, 2}, 0.09);
  for (int a = 0; a < arms; ++a) {
    const double phi = 2 * M_PI * a / arms;
    const Vector3d d(std::cos(phi), std::sin(phi), 0);
    const std::size_t m = add(t, at(f), Vector3d(0, 0, 2) + 0.5 * d, 0.05);
    add(t, at(m), Vector3d(0, 0, 2) + 1.0 * d, 0.04);
  }
  build_topology(t);
  return t;
}

std::vector<std::string> names(const Tree& t) {
  std::vector<std::string> out;
  for (const TopoNode& n : t.nodes) out.push_back(node_name(n));
  return out;
}

// The paper's Figure 5 (Table 1): N11 → N21; N21 → N31, N32, N33; N31 → N41; N33 → N42,
// N43; N41 → N51, N52, N53; N43 → N54. N31 and N43 have one child, so they are joints. The
// trunk has a path node halfway; every other segment is one edge of length 5, 4, 3, 2 or 1.
Tree paper_tree() {
  Tree t;
  const std::size_t n11 = add(t, -1, {0, 0, 0}, 0.5);
  const std::size_t mid = add(t, at(n11), {0, 0, 2}, 0.45);
  const std::size_t n21 = add(t, at(mid), {0, 0, 4}, 0.4);
  const std::size_t n31 = add(t, at(n21), {-3, 0, 8}, 0.3, true);
  add(t, at(n21), {0, 0, 6}, 0.2);  // N32
  const std::size_t n33 = add(t, at(n21), {3, 0, 8}, 0.25);
  const std::size_t n41 = add(t, at(n31), {-3, 0, 10}, 0.2);
  add(t, at(n33), {7, 0, 8}, 0.1);  // N42
  const std::size_t n43 = add(t, at(n33), {3, 0, 11}, 0.2, true);
  add(t, at(n41), {-6, 0, 14}, 0.1);  // N51
  add(t, at(n41), {-3, 0, 12}, 0.1);  // N52
  add(t, at(n41), {0, 0, 14}, 0.1);   // N53
  add(t, at(n43), {3, 0, 12}, 0.1);   // N54
  build_topology(t);
  return t;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

void check_frame(const Segment& s) {
  const Eigen::Matrix3d& f = s.frame;
  CHECK((f.transpose() * f - Eigen::Matrix3d::Identity()).norm() < 1e-12);
  CHECK(f.determinant() == doctest::Approx(1));  // right-handed: H x L = U
  CHECK(std::abs(f.col(1).z()) < 1e-12);         // L horizontal
}

}  // namespace

TEST_CASE("topology: a Y fork and a K fork are classified by their children") {
  const Tree y = fork(2);
  // The root, the fork at z = 2 and two tips; the stem's middle node is a path node.
  REQUIRE(y.nodes.size() == 4);
  CHECK(names(y) == std::vector<std::string>{"N1.1", "N2.1", "N3.1", "N3.2"});
  CHECK(y.nodes[1].skeleton == 2);
  CHECK(y.nodes[1].children == std::vector<std::size_t>{2, 3});
  CHECK(fork_class(y.nodes[1].children.size()) == "Y");
  CHECK(fork_class(y.nodes[2].children.size()) == "tip");
  CHECK(y.nodes[3].parent == 1);
  CHECK(y.nodes[3].layer == 3);
  REQUIRE(y.segments.size() == 3);
  CHECK(segment_name(y.segments[0]) == "L1.1");
  CHECK(y.segments[0].path == std::vector<std::size_t>{0, 1, 2});
  CHECK(y.segments[0].children == std::vector<std::size_t>{1, 2});
  CHECK(segment_name(y.segments[2]) == "L2.2");
  CHECK(y.segments[2].parent == 0);
  CHECK(y.segments[2].length == doctest::Approx(1));
  // The fork's radius (0.09) belongs to the stem: an arm starts with its first node's 0.05.
  CHECK(y.segments[0].radius == 0.1);
  CHECK(y.segments[1].radius == 0.05);
  CHECK(y.segments[1].attenuation == doctest::Approx(0.5));
  // Arm 2 goes along -x: H = -X, L = Z x H = -Y, U = H x L = Z.
  CHECK((y.segments[2].frame.col(0) - Vector3d(-1, 0, 0)).norm() < 1e-12);
  CHECK((y.segments[2].frame.col(1) - Vector3d(0, -1, 0)).norm() < 1e-12);
  CHECK((y.segments[2].frame.col(2) - Vector3d(0, 0, 1)).norm() < 1e-12);

  const Tree k = fork(3);
  REQUIRE(k.nodes.size() == 5);
  CHECK(names(k) == std::vector<std::string>{"N1.1", "N2.1", "N3.1", "N3.2", "N3.3"});
  CHECK(fork_class(k.nodes[1].children.size()) == "K");
  CHECK(k.segments.size() == 4);
  CHECK(segment_name(k.segments[3]) == "L2.3");
  for (const Segment& s : k.segments) check_frame(s);
  CHECK(fork_class(4) == "N4");
  CHECK(fork_class(1) == "I");
}

TEST_CASE("topology: a straight chain is one segment") {
  // 11 nodes from (1, 2, 3) along (3, 0, 4) / 5 in steps of 0.5: length 5.
  Tree t;
  const Vector3d d(0.6, 0, 0.8);
  add(t, -1, {1, 2, 3}, 0.2);
  for (int k = 1; k <= 10; ++k) add(t, k - 1, Vector3d(1, 2, 3) + 0.5 * k * d, 0.2 - 0.01 * k);
  build_topology(t);
  REQUIRE(t.nodes.size() == 2);
  REQUIRE(t.segments.size() == 1);
  const Segment& s = t.segments[0];
  CHECK(s.path.size() == 11);
  CHECK(s.length == doctest::Approx(5));
  CHECK(s.radius == 0.2);  // the root has one child: its own radius
  CHECK(s.attenuation == 1);
  CHECK(s.parent == -1);
  CHECK(t.nodes[1].layer == 2);
  // H = (0.6, 0, 0.8); L = Z x H = (0, 0.6, 0) normalised = Y; U = H x L = (-0.8, 0, 0.6).
  CHECK((s.frame.col(0) - d).norm() < 1e-12);
  CHECK((s.frame.col(1) - Vector3d(0, 1, 0)).norm() < 1e-12);
  CHECK((s.frame.col(2) - Vector3d(-0.8, 0, 0.6)).norm() < 1e-12);
  check_frame(s);

  // Vertical: the turtle's initial frame H = Z, L = -X, U = -Y.
  Tree v;
  add(v, -1, {0, 0, 0}, 0.1);
  add(v, 0, {0, 0, 2}, 0.1);
  build_topology(v);
  REQUIRE(v.segments.size() == 1);
  CHECK((v.segments[0].frame.col(1) - Vector3d(-1, 0, 0)).norm() < 1e-12);
  CHECK((v.segments[0].frame.col(2) - Vector3d(0, -1, 0)).norm() < 1e-12);
}

TEST_CASE("topology: the paper's tree gives its Tables 1-3") {
  const Tree t = paper_tree();
  REQUIRE(t.nodes.size() == 12);
  REQUIRE(t.segments.size() == 11);
  const fs::path dir = lsys::test::fresh_dir("tables") / "out";
  write_tables(t, dir.string(),
               [](const Vector3d& p) -> Vector3d { return p + Vector3d(10, 20, 30); });

  // Table 1, with the positions moved by (10, 20, 30).
  CHECK(slurp(dir / "nodes.csv") ==
        "node,parent,children,x,y,z,radius,layer\n"
        "N1.1,,N2.1,10,20,30,0.5,1\n"
        "N2.1,N1.1,N3.1 N3.2 N3.3,10,20,34,0.4,2\n"
        "N3.1,N2.1,N4.1,7,20,38,0.3,3\n"
        "N3.2,N2.1,,10,20,36,0.2,3\n"
        "N3.3,N2.1,N4.2 N4.3,13,20,38,0.25,3\n"
        "N4.1,N3.1,N5.1 N5.2 N5.3,7,20,40,0.2,4\n"
        "N4.2,N3.3,,17,20,38,0.1,4\n"
        "N4.3,N3.3,N5.4,13,20,41,0.2,4\n"
        "N5.1,N4.1,,4,20,44,0.1,5\n"
        "N5.2,N4.1,,7,20,42,0.1,5\n"
        "N5.3,N4.1,,10,20,44,0.1,5\n"
        "N5.4,N4.3,,13,20,42,0.1,5\n");
  // Table 2 as printed in the paper.
  CHECK(slurp(dir / "segments.csv") ==
        "segment,parent,children\n"
        "L1.1,,L2.1 L2.2 L2.3\n"
        "L2.1,L1.1,L3.1\n"
        "L2.2,L1.1,\n"
        "L2.3,L1.1,L3.2 L3.3\n"
        "L3.1,L2.1,L4.1 L4.2 L4.3\n"
        "L3.2,L2.3,\n"
        "L3.3,L2.3,L4.4\n"
        "L4.1,L3.1,\n"
        "L4.2,L3.1,\n"
        "L4.3,L3.1,\n"
        "L4.4,L3.3,\n");
  // Table 3 without the paper's typos (it starts L2.3 at N1.1, L3.1 at N2.1, L3.2 and L3.3
  // at "N2.3").
  CHECK(slurp(dir / "segment-nodes.csv") ==
        "segment,start,end,length\n"
        "L1.1,N1.1,N2.1,4\n"
        "L2.1,N2.1,N3.1,5\n"
        "L2.2,N2.1,N3.2,2\n"
        "L2.3,N2.1,N3.3,5\n"
        "L3.1,N3.1,N4.1,2\n"
        "L3.2,N3.3,N4.2,4\n"
        "L3.3,N3.3,N4.3,3\n"
        "L4.1,N4.1,N5.1,5\n"
        "L4.2,N4.1,N5.2,2\n"
        "L4.3,N4.1,N5.3,5\n"
        "L4.4,N4.3,N5.4,1\n");

  const std::vector<std::string> p = lines_of(slurp(dir / "parameters.csv"));
  REQUIRE(p.size() == 12);
  CHECK(p[0] == "segment,hx,hy,hz,lx,ly,lz,ux,uy,uz,length,radius,attenuation,fork");
  // L1.1 is vertical: the turtle's frame; r is N1.1's (the root has one child); ends at a K.
  CHECK(p[1] == "L1.1,0,0,1,-1,0,0,0,-1,0,4,0.5,1,K");
  // L2.1: H = (-3, 0, 4) / 5, L = -Y, U = (0.8, 0, 0.6); r is N3.1's, as N2.1 is a fork;
  // a = 0.3 / 0.5; it ends at a joint.
  CHECK(p[2] == "L2.1,-0.6,0,0.8,0,-1,0,0.8,0,0.6,5,0.3,0.6,I");
  // L3.2 is horizontal along +X: L = Y, U = Z; r = N4.2's 0.1, a = 0.1 / 0.25.
  CHECK(p[6] == "L3.2,1,0,0,0,1,0,0,0,1,4,0.1,0.4,tip");
  // L4.4 starts at the joint N4.3 and takes its radius: a = 0.2 / 0.2.
  CHECK(p[11] == "L4.4,0,0,1,-1,0,0,0,-1,0,1,0.2,1,tip");
  std::vector<std::string> forks;
  for (std::size_t k = 1; k < p.size(); ++k) forks.push_back(p[k].substr(p[k].rfind(',') + 1));
  CHECK(forks == std::vector<std::string>{"K", "I", "tip", "Y", "K", "tip", "I", "tip", "tip",
                                          "tip", "tip"});
  fs::remove_all(dir.parent_path());
}

TEST_CASE("topology: a path node is not a topological node unless it is a joint") {
  Tree t = paper_tree();
  t.joints.erase(std::find(t.joints.begin(), t.joints.end(), 3));  // N3.1: now a path node
  // of a segment from N2.1 to N4.1
  build_topology(t);
  CHECK(t.nodes.size() == 11);
  CHECK(t.segments[0].children.size() == 3);
  CHECK(t.segments[1].path == std::vector<std::size_t>{2, 3, 6});
  CHECK(node_name(t.nodes[t.segments[1].end]) == "N3.1");
  CHECK(fork_class(t.nodes[t.segments[1].end].children.size()) == "K");
}

TEST_CASE("topology: a skeleton that is not one tree is refused") {
  Tree t;
  add(t, -1, {0, 0, 0}, 0.1);
  add(t, 0, {0, 0, 1}, 0.1);
  add(t, -1, {1, 0, 0}, 0.1);  // a second root
  CHECK_THROWS_AS(build_topology(t), lsys::core::InternalError);
  t.skeleton[2].parent = 7;
  CHECK_THROWS_AS(build_topology(t), lsys::core::InternalError);
  Tree empty;
  build_topology(empty);
  CHECK(empty.nodes.empty());
}

TEST_CASE("topology: write_tables reports a folder it cannot make") {
  const fs::path dir = lsys::test::fresh_dir("tables-fail");
  lsys::test::write_file(dir / "file", "x");
  const Tree t = fork(2);
  CHECK_THROWS_AS(write_tables(t, (dir / "file" / "out").string(),
                               [](const Vector3d& p) -> Vector3d { return p; }),
                  lsys::core::IoError);
  fs::remove_all(dir);
}
