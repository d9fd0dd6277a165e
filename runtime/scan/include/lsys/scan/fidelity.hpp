// How faithfully a program regrows a tree: for each seed, the program is grown
// (grow::grow, the derivation seeded with it, for the program's derivation length), meshed
// (mesh::build, default options: tubes), scanned with the virtual scanner (no foliage, no
// noise, no drop-out) and the scan compared with the reference (compare_clouds). Where the
// grammar grows from and where the reference lies do not matter: the comparison aligns the
// stem feet.
//
// Scan rule: the stations are scan()'s default ones (a circle at distance d from the centre
// of the tree's bounding box, d from the tree's size), and the angular step is chosen so
// that kRaysPerVoxel rays span one voxel width at that distance, the voxel being the grown
// tree's height / kVoxelsPerHeight (what compare_clouds uses for a reference that tall):
// step = height / (kVoxelsPerHeight kRaysPerVoxel d) radians. That is about 500 rays over
// the tree's height from each station, whatever its size.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "lsys/core/error.hpp"
#include "lsys/core/point_cloud.hpp"
#include "lsys/ir/program.hpp"
#include "lsys/mesh/mesh.hpp"
#include "lsys/scan/compare.hpp"
#include "lsys/scan/scan.hpp"

namespace lsys::scan {

// Rays across a voxel at the stations' distance: enough that the scan fills every voxel the
// tree passes through (a twig a tenth of a voxel thick still takes a ray or two).
inline constexpr double kRaysPerVoxel = 20;

struct FidelityOptions {
  std::vector<std::uint64_t> seeds = {1, 2, 3};  // one regrowth each; not empty
  int stations = 3;                              // 1 to 255
  unsigned threads = 0;                          // 0: every core
};

struct SeedFidelity {
  std::uint64_t seed = 0;
  CloudComparison comparison;
};

struct Fidelity {
  std::vector<SeedFidelity> seeds;  // in the order of FidelityOptions::seeds
  CloudComparison mean;             // each field's mean over the seeds (counts rounded)
};

// The program could not be regrown, meshed or scanned: "seed N: why" (the derivation's,
// turtle's, mesh's or scanner's message).
struct FidelityError : core::InputError {
  using core::InputError::InputError;
};

// The angular step (degrees) of the scan rule at the top of this file for a mesh scanned from
// the stations of `o` (o.stations, o.distance). Throws ScanError for a mesh with no triangles
// or no height.
double fidelity_angular_step(const mesh::Mesh& m, const ScanOptions& o);

// The cloud fidelity() compares for one seed: the scan of the regrown tree, in the frame the
// program grows in (origin 0). Throws FidelityError.
core::PointCloud regrown_scan(const ir::Program& program, std::uint64_t seed,
                              const FidelityOptions& options);

// Throws CompareError (naming `reference_name`) for a reference compare_clouds refuses,
// before any regrowth; FidelityError for a program that does not regrow, and for options
// out of range.
Fidelity fidelity(const ir::Program& program, const core::PointCloud& reference,
                  const FidelityOptions& options = {},
                  const std::string& reference_name = "the reference");

// {"seeds": [{"seed", ...the fields of the comparison's JSON}], "mean": {...the
// comparison's JSON}}.
std::string to_json(const Fidelity& f);

}  // namespace lsys::scan
