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
