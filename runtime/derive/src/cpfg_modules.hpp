// The string as cpfg's derivation scans it (runtime/derive/src/cpfg.cpp): modules one after
// the other, each with its parameters, and the conversions from and to the engine's String.
#pragma once

#include <cstdint>
#include <vector>

#include "lsys/derive/derive.hpp"

namespace lsys::derive {

// Symbols, parameters, and where each module's parameters start (one entry more than the
// modules).
struct CpfgModules {
  std::vector<ir::SymbolId> sym;
  std::vector<double> par;
  std::vector<std::uint64_t> at{0};

  std::size_t size() const { return sym.size(); }
  const double* params(std::size_t i) const { return par.data() + at[i]; }
  void push(ir::SymbolId s, const double* p, std::uint32_t n) {
    sym.push_back(s);
    par.insert(par.end(), p, p + n);
    at.push_back(par.size());
  }
};

// cpfg keeps every parameter of the string as a C float.
inline double single(double v) {
  return static_cast<double>(static_cast<float>(v));
}

// The index of the bracket that matches each bracket of `m` (kNoMatch elsewhere and for an
// unmatched one), for skipping branches.
constexpr std::size_t kNoMatch = static_cast<std::size_t>(-1);
std::vector<std::size_t> matching_brackets(const CpfgModules& m, ir::SymbolId left,
                                           ir::SymbolId right);
// Where the branch that holds i ends: at its ']', or the end of the string.
std::size_t branch_end(const CpfgModules& m, std::size_t i, ir::SymbolId left, ir::SymbolId right);

CpfgModules modules_of(const ir::Program& p, const String& s);
String string_of(const ir::Program& p, const CpfgModules& m);

}  // namespace lsys::derive
