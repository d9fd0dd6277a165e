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

// Compact mode's model of a tree (see fit_compact): its main limbs one by one, and what
// generates the finer branches, by branching order, each rounded to the digits written.
struct CompactStatistics {
  // A limb: the stem (limb 0) or one of the largest branches, grown as an arc of constant
  // curvature. Limbs on one parent are consecutive, by position.
  struct Limb {
    int parent = -1;        // -1 for the stem
    int order = 0;          // its parent's plus one
    double position = 0;    // arc length on the parent where it starts
    double roll = 0;        // about the parent's heading there (degrees)
    double angle = 0;       // then down from it (degrees)
    double twist = 0;       // then about its own heading, to the side it bends to
    double length = 0;      // along the arc
    double width = 0;       // diameter at its base
    double end_width = 0;   // and at its end
    double bend = 0;        // turn per unit of length (degrees)
    std::size_t first = 0;  // its first limb (the number of limbs when none)
  };
  // What grows the branches that are not limbs, by order: a growth unit of an axis of order
  // o sprouts one lateral of order o + 1 with chance lateral[o], rolled by divergence[o]
  // from the one before; a lateral of order o leaves rolled phase[o] from its parent's down
  // side and angle[o] from its heading, length[o] long and slenderness[o] times as thick
  // (but no thicker than its parent), its elevation falling by bend[o] per unit of length
  // (degrees).
  struct Orders {
    std::vector<double> lateral, divergence, phase, angle, length, slenderness, bend;
  };
  // The crown's envelope: the largest horizontal distance from the root's vertical of the
  // tree's skeleton, by height band (of top / bands) and azimuth sector (of 360° / sectors
  // from -180°), radius[band * sectors + sector]; branches that grow out of it stop.
  struct Envelope {
    int bands = 0, sectors = 0;
    double top = 0;
    std::vector<double> radius;
  };

  double unit = 0;  // the length an axis grows in a derivation step
  int age = 0;      // the derivation length: the steps that grow the whole tree
  std::vector<Limb> limbs;
  Orders orders;
  Envelope envelope;
  // The measured tree's figures for the header (the paper's Table 4): its segments, layers,
  // topological nodes and skeleton nodes.
  std::size_t branches = 0, nodes = 0, skeleton_nodes = 0;
  int layers = 0;
};

// Fits compact mode's statistics to the tree. Throws core::InputError when the tree has no segment.
CompactStatistics fit_compact(const Tree& tree);

// Compact mode: the limbs in tables and a few productions that grow them and generate the
// finer branches inside the crown's envelope, a tree of the same shape and architecture.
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
