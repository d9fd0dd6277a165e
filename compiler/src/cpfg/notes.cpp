#include "notes.hpp"

#include <set>
#include <string>

#include <fmt/format.h>

#include "lsys/ir/cpfg_alphabet.hpp"

namespace lsys::cpfg {

namespace {

class Notes {
 public:
  Notes(bool drawn, Diagnostics& d) : drawn_(drawn), d_(d) {}

  void modules(const std::vector<ast::Module>& ms) {
    for (const ast::Module& m : ms) module(m);
  }

 private:
  void module(const ast::Module& m) {
    // '{(n)' for n other than 0 starts one of cpfg's spline curves, not a polygon.
    const bool curve = m.name == "{" && !m.args.empty() &&
                       !(m.args[0].kind == ast::Expr::Kind::Number && m.args[0].number == 0);
    if (curve) {
      if (drawn_ && said_.insert("{(n)").second)
        d_.warning(m.span,
                   "cpfg's spline curves ('{(n)' for n from 1 to 4, through the points "
                   "of F and f) are not drawn by lsys");
      return;
    }
    if (!said_.insert(m.name).second) return;
    if (m.name == "?E") {
      d_.warning(m.span,
                 "'?E' is answered by an environment program, which lsys does not run: its "
                 "parameters stay as the L-system gives them (as cpfg's without -e)");
      return;
    }
    const auto args = static_cast<std::uint32_t>(m.args.size());
    if (drawn_ && m.name.size() > 1 && m.name[0] == '@' &&
        ir::cpfg_action(m.name, args) == ir::CpfgAction::None)
      d_.warning(m.span, fmt::format("cpfg's '{}' is not drawn by lsys (textures, labels and "
                                     "other rendering commands are left out)",
                                     m.name));
  }

  bool drawn_;
  Diagnostics& d_;
  std::set<std::string, std::less<>> said_;
};

}  // namespace

void note_left_out(const ast::File& file, bool drawn, Diagnostics& diagnostics) {
  Notes notes(drawn, diagnostics);
  for (const ast::Statement& st : file.statements) {
    if (const auto* a = std::get_if<ast::Axiom>(&st.body)) notes.modules(a->modules);
    if (const auto* p = std::get_if<ast::Production>(&st.body)) notes.modules(p->successor);
  }
}

}  // namespace lsys::cpfg
