// Pass "probabilities": the constant probabilities of productions that compete (same rule
// set, predecessor, contexts and condition) should sum to 1.
#include <cmath>
#include <map>
#include <tuple>

#include <fmt/format.h>

#include "lsys/compiler/printer.hpp"
#include "passes.hpp"

namespace lsys::passes {

void probabilities(Context& ctx) {
  struct Group {
    double sum = 0;
    bool constant = true;
    Span first;
  };
  std::map<std::string, Group> groups;
  std::vector<std::string> order;
  for (const ProductionRef& ref : ctx.productions) {
    const ast::Production& p = *ref.production;
    if (!p.probability) continue;
    ast::Production key = p;
    key.successor.clear();
    key.probability.reset();
    std::string k =
        fmt::format("{}|{}|{}", ref.lsystem, static_cast<int>(ref.section), print_production(key));
    auto [it, inserted] = groups.try_emplace(k);
    if (inserted) {
      it->second.first = p.predecessor.span;
      order.push_back(k);
    }
    // Formals make a probability depend on the module: such a group is not checked.
    Diagnostics scratch;
    Context probe(scratch, ctx.options);
    probe.defines = ctx.defines;
    probe.tables = ctx.tables;
    probe.table_values = ctx.table_values;
    std::optional<double> v = fold(*p.probability, probe, "a probability");
    if (!v) {
      it->second.constant = false;
      continue;
    }
    if (*v < 0)
      ctx.diagnostics.error(p.probability->span, fmt::format("negative probability {}", *v));
    it->second.sum += *v;
  }
  for (const std::string& k : order) {
    const Group& g = groups[k];
    if (g.constant && std::fabs(g.sum - 1) > 1e-9)
      ctx.diagnostics.warning(g.first, fmt::format("the probabilities of these productions sum "
                                                   "to {}, not 1",
                                                   g.sum));
  }
}

}  // namespace lsys::passes
