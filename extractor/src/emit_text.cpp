// A built grammar as text: the canonical printer, told the module names the grammar declares.
#include <variant>

#include "lsys/compiler/printer.hpp"
#include "lsys/extractor/emit.hpp"

namespace lsys::extract {

std::string text(const Grammar& g) {
  DeclaredNames names;
  for (const ast::Statement& st : g.file.statements)
    if (const auto* d = std::get_if<ast::ModuleDecl>(&st.body))
      for (const ast::Pattern& m : d->modules) names.insert(m.name);
  return print(g.file, names);
}

}  // namespace lsys::extract
