#include "cpfg_lsystems.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "lsys/derive/derive.hpp"

namespace lsys::derive {

CpfgLsystems::CpfgLsystems(const ir::Program& p) {
  lsystems_.push_back({p.number, &p.skipped_in_context, p.decomposition.maximum_depth,
                       p.interpretation.maximum_depth, p.stochastic, p.ring, p.homomorphism_seed});
  for (const ir::SubLsystem& l : p.sub_lsystems)
    lsystems_.push_back({l.number, &l.skipped_in_context, l.depth_decomposition,
                         l.depth_interpretation, l.stochastic, l.ring, l.homomorphism_seed});
  role_.assign(p.symbols.size(), Role::None);
  for (ir::SymbolId s = 0; s < p.symbols.size(); ++s) {
    if (p.symbols[s].name == "?" && p.symbols[s].arity >= 1) role_[s] = Role::Start;
    if (p.symbols[s].name == "$") role_[s] = Role::End;
  }
  for (const ir::Rule& r : p.interpretation.rules) homomorphism_ = homomorphism_ || r.lsystem == 0;
}

std::size_t CpfgLsystems::cut_end(const CpfgModules& m, std::size_t i, ir::SymbolId left,
                                  ir::SymbolId right) const {
  int depth = 0, sub = 0;
  for (std::size_t j = i + 1; j < m.size(); ++j) {
    const ir::SymbolId s = m.sym[j];
    if (s == left) ++depth;
    if (s == right && depth-- == 0) return j;
    if (role_[s] == Role::Start) ++sub;
    if (role_[s] == Role::End && sub-- == 0) return j;
  }
  return m.size();
}

void CpfgLsystems::follow(ir::SymbolId symbol, const double* params, std::uint64_t position,
                          std::uint32_t step) {
  if (role_[symbol] == Role::End && !entered_.empty()) {
    current_ = entered_.back();
    entered_.pop_back();
  }
  if (role_[symbol] != Role::Start) return;
  const double n = params[0];
  std::uint32_t to = 0;
  while (to < lsystems_.size() && static_cast<int>(lsystems_[to].number) != static_cast<int>(n))
    ++to;
  if (to == lsystems_.size())
    throw DerivationError(
        fmt::format("derivation step {}: '?({:g})' at position {} of the "
                    "string names L-system {:g}, which the file does not have",
                    step, n, position, n));
  if (to == current_ || std::find(entered_.begin(), entered_.end(), to) != entered_.end())
    throw DerivationError(
        fmt::format("derivation step {}: '?({:g})' at position {} of the "
                    "string enters L-system {:g} inside itself",
                    step, n, position, n));
  entered_.push_back(current_);
  current_ = to;
}

}  // namespace lsys::derive
