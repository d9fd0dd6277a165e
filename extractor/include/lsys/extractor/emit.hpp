// Writing what the extractor found: the paper's Tables 1-3 (and the F_ij parameters) as CSV,
// and the grammar, built as an AST so that the canonical printer writes it: it parses, checks
// with no warning and is already formatted.
#pragma once

#include <cstddef>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "lsys/compiler/ast.hpp"
#include "lsys/extractor/tree.hpp"

namespace lsys::extract {

enum class Mode { Exact, Compact };

// What the header of a written grammar tells: where it came from and how.
struct Provenance {
  std::string source;                // the cloud's file name
  std::size_t points = 0;            // points read
  std::vector<std::string> options;  // the options used, e.g. "slicing geodesic", "interval 0.03"
};

struct Grammar {
  ast::File file;
  std::size_t productions = 0;
  std::size_t symbols = 0;  // modules in the axiom and every successor
  int layers = 0;           // derivation steps that regrow the tree
};

// Exact mode: regrows the measured skeleton, one derivation step per topological layer, with
// the measured parameters in constant tables. The tree grows from the origin; the root's
// position is in the header. Throws core::InputError when the tree has no segment.
Grammar exact_grammar(const Tree& tree, const Provenance& from);

// Compact mode's statistics of a tree (see fit_compact): its fork classes and how often they
// occur, medians of its angles, lengths and attenuations, each rounded to the digits written.
struct CompactStatistics {
  // A fork class (its number of children) and how often it occurs.
  using Frequencies = std::map<std::size_t, std::size_t>;
  // The divergence when no two forks follow on an axis: the golden angle (degrees).
  static constexpr double kGolden = 137.5;

  int layers = 0, leader_layers = 0;  // leader_layers: the layer of the leader's last node
  std::size_t root_children = 0;
  double length0 = 0, width0 = 0, lean = 0, root_side = 0;
  double leader_divergence = kGolden, divergence = kGolden, bend = 0;
  std::map<std::size_t, double> main_angle, side_angle;         // by number of children
  Frequencies leader, side;                                     // over the layers before the last
  std::vector<Frequencies> side_by_layer;                       // by layer, from 1
  std::vector<double> length_leader, length_main, length_side;  // by segment layer, from 1
  std::vector<double> att_leader, att_main, att_side;           // by segment layer, from 1
  // The measured tree's figures for the header (the paper's Table 4): its segments, its
  // topological nodes and its skeleton nodes.
  std::size_t branches = 0, nodes = 0, skeleton_nodes = 0;
};

// Fits compact mode's statistics to the tree. Throws core::InputError when the tree has no segment.
CompactStatistics fit_compact(const Tree& tree);

// Compact mode: a few parametric productions per fork class (Y, K, n-ary) with the fitted
// statistics, that grow a tree of the same architecture.
Grammar compact_grammar(const CompactStatistics& statistics, const Provenance& from);

// Both: compact_grammar(fit_compact(tree), from).
Grammar compact_grammar(const Tree& tree, const Provenance& from);

// The grammar as the canonical printer writes it, with the module names it declares.
std::string text(const Grammar& g);

// Writes nodes.csv (Table 1), segments.csv (Table 2), segment-nodes.csv (Table 3) and
// parameters.csv (F_ij(d, l, r, a)) into `dir`, creating it. `to_file` maps working-frame
// positions to the cloud's frame. Throws core::IoError when a folder or file cannot be made
// or written.
void write_tables(const Tree& tree, const std::string& dir,
                  const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& to_file);

}  // namespace lsys::extract
