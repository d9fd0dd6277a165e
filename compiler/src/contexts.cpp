#include <set>

#include "passes.hpp"

namespace lsys::passes {

std::vector<bool> skipped_in_context(const ir::Program& p, const ast::SymbolList* list, bool cpfg) {
  std::vector<bool> out(p.symbols.size(), false);
  if (!list) return out;
  std::set<std::string, std::less<>> named;
  for (const ast::Pattern& s : list->symbols) named.insert(s.name);
  for (ir::SymbolId s = 0; s < p.symbols.size(); ++s) {
    if (!cpfg && (s == p.left_bracket || s == p.right_bracket)) continue;
    out[s] = (named.count(p.symbols[s].name) != 0) != list->consider;
  }
  return out;
}

}  // namespace lsys::passes
