#include "cpfg_modules.hpp"

#include <algorithm>

namespace lsys::derive {

namespace {

template <typename Sym>
ModuleString<Sym> module_string(const CpfgModules& m) {
  ModuleString<Sym> s;
  s.symbols = Buffer<Sym>(m.size());
  for (std::size_t i = 0; i < m.size(); ++i) s.symbols[i] = static_cast<Sym>(m.sym[i]);
  s.params = Buffer<double>(m.par.size());
  std::copy(m.par.begin(), m.par.end(), s.params.data());
  s.checkpoints = Buffer<std::uint64_t>(m.size() / kCheckpoint + 1);
  for (std::size_t i = 0; i < m.size(); i += kCheckpoint) s.checkpoints[i / kCheckpoint] = m.at[i];
  return s;
}

}  // namespace

std::vector<std::size_t> matching_brackets(const CpfgModules& m, ir::SymbolId left,
                                           ir::SymbolId right) {
  std::vector<std::size_t> match(m.size(), kNoMatch);
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < m.size(); ++i) {
    if (m.sym[i] == left) open.push_back(i);
    if (m.sym[i] == right && !open.empty()) {
      match[i] = open.back();
      match[open.back()] = i;
      open.pop_back();
    }
  }
  return match;
}

std::size_t branch_end(const CpfgModules& m, std::size_t i, ir::SymbolId left, ir::SymbolId right) {
  int depth = 0;
  for (std::size_t j = i + 1; j < m.size(); ++j) {
    if (m.sym[j] == left) ++depth;
    if (m.sym[j] == right && depth-- == 0) return j;
  }
  return m.size();
}

CpfgModules modules_of(const ir::Program& p, const String& s) {
  CpfgModules m;
  s.for_each(
      p, [&](ir::SymbolId id, const double* params) { m.push(id, params, p.symbols[id].arity); });
  return m;
}

String string_of(const ir::Program& p, const CpfgModules& m) {
  return p.symbols.size() <= 256 ? String(module_string<std::uint8_t>(m))
                                 : String(module_string<std::uint16_t>(m));
}

}  // namespace lsys::derive
