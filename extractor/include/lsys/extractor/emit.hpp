// Writing what the extractor found: the paper's Tables 1-3 (and the F_ij parameters) as CSV,
// and the grammar, built as an AST so that the canonical printer writes it: it parses, checks
// with no warning and is already formatted.
#pragma once

#include <functional>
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

// Compact mode: a few parametric productions per fork class (Y, K, n-ary) with fitted
// statistics that grow a tree of the same architecture. Throws core::InputError when the tree has
// no segment.
Grammar compact_grammar(const Tree& tree, const Provenance& from);

// The grammar as the canonical printer writes it, with the module names it declares.
std::string text(const Grammar& g);

// Writes nodes.csv (Table 1), segments.csv (Table 2), segment-nodes.csv (Table 3) and
// parameters.csv (F_ij(d, l, r, a)) into `dir`, creating it. `to_file` maps working-frame
// positions to the cloud's frame. Throws std::filesystem::filesystem_error when a folder or
// file cannot be made or written.
void write_tables(const Tree& tree, const std::string& dir,
                  const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& to_file);

}  // namespace lsys::extract
