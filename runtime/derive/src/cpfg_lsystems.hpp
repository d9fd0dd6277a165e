// The L-systems of a cpfg file as its derivation scans a string: the first, and each
// sub-L-system that a '?(n, ...)' enters until its '$' (docs/cpfg.md, "Sub-L-systems").
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include "cpfg_modules.hpp"
#include "lsys/ir/program.hpp"

namespace lsys::derive {

// What an L-system of the file sets for its modules.
struct CpfgLsystem {
  double number;                     // its id, as '?(n)' names it
  const std::vector<bool>* skipped;  // by contexts, per symbol
  std::uint32_t depth_decomposition, depth_interpretation;
  bool stochastic, ring;
  std::optional<std::uint64_t> homomorphism_seed;
};

class CpfgLsystems {
 public:
  explicit CpfgLsystems(const ir::Program& p);

  // The first L-system current, no sub-L-system entered.
  void restart() {
    current_ = 0;
    entered_.clear();
  }

  // Follows the module `symbol` (its parameters `params`) at `position` of the string:
  // '?(n, ...)' enters L-system n, '$' leaves the one entered last (an unmatched '$' is
  // ignored, as cpfg warns and goes on). Entering an L-system the file does not have, or one
  // already entered, is an error naming the step.
  void follow(ir::SymbolId symbol, const double* params, std::uint64_t position,
              std::uint32_t step);

  // Where a cut at i of `m` stops: at the ']' that closes its branch, at the '$' that ends the
  // sub-L-system it is in, or at the end of the string.
  std::size_t cut_end(const CpfgModules& m, std::size_t i, ir::SymbolId left,
                      ir::SymbolId right) const;
  std::uint32_t current() const { return current_; }
  const CpfgLsystem& settings() const { return lsystems_[current_]; }
  const CpfgLsystem& first() const { return lsystems_[0]; }
  std::uint32_t count() const { return static_cast<std::uint32_t>(lsystems_.size()); }
  const CpfgLsystem& at(std::uint32_t l) const { return lsystems_[l]; }
  // Whether the first L-system has a homomorphism (without one cpfg applies none).
  bool homomorphism() const { return homomorphism_; }

 private:
  enum class Role : std::uint8_t { None, Start, End };

  std::vector<CpfgLsystem> lsystems_;
  std::vector<Role> role_;  // per symbol
  bool homomorphism_ = false;
  std::uint32_t current_ = 0;
  std::vector<std::uint32_t> entered_;  // the L-systems to go back to, innermost last
};

}  // namespace lsys::derive
