// Pass "modules": one arity per module name, balanced brackets, valid predecessors.
#include <fmt/format.h>

#include "lsys/ir/turtle_alphabet.hpp"
#include "passes.hpp"

namespace lsys::passes {

namespace {

// Whether a module is the turtle symbol of `action`.
bool is(std::string_view name, ir::TurtleAction action) {
  const ir::TurtleSymbol* t = ir::find_turtle_symbol(name);
  return t != nullptr && t->action == action;
}

bool is_bracket(std::string_view name) {
  return is(name, ir::TurtleAction::Push) || is(name, ir::TurtleAction::Pop);
}

class ModuleCheck {
 public:
  explicit ModuleCheck(Context& ctx) : ctx_(ctx) {}

  void declare(const ast::Pattern& p) {
    auto arity = static_cast<std::uint32_t>(p.formals.size());
    if (ir::is_turtle_name(p.name)) {
      ctx_.diagnostics.error(p.span,
                             fmt::format("'{}' is a turtle module and cannot be declared", p.name));
      return;
    }
    auto [it, inserted] = ctx_.arities.emplace(p.name, Context::Arity{arity, p.span, true});
    if (!inserted)
      ctx_.diagnostics.error(p.span, fmt::format("module '{}' is declared twice (first at line {})",
                                                 p.name, it->second.first.line));
  }

  void use(const std::string& name, std::size_t count, Span span) {
    auto arity = static_cast<std::uint32_t>(count);
    // The turtle's modules take any parameters, but the structural ones none and the queries
    // three.
    const ir::TurtleSymbol* t = ir::find_turtle_symbol(name);
    if (t && t->structural) {
      if (arity != 0)
        ctx_.diagnostics.error(span,
                               fmt::format("'{}' takes no parameters, found {}", name, arity));
      return;
    }
    if (t && ir::is_query(t->action)) {
      if (arity != ir::kQueryArity)
        ctx_.diagnostics.error(
            span, fmt::format("query module '{}' takes {} parameters (x, y, z), found {}", name,
                              ir::kQueryArity, arity));
      return;
    }
    if (ir::is_turtle_name(name) || ctx_.cpfg) return;
    auto [it, inserted] = ctx_.arities.emplace(name, Context::Arity{arity, span, false});
    if (inserted || it->second.arity == arity) return;
    ctx_.diagnostics.error(
        span,
        fmt::format("module '{}' has {} parameter{} ({} at line {}), found {}", name,
                    it->second.arity, it->second.arity == 1 ? "" : "s",
                    it->second.declared ? "declared" : "first used", it->second.first.line, arity));
  }

  void sequence(const std::vector<ast::Module>& modules) {
    std::vector<Span> open;
    for (const ast::Module& m : modules) {
      use(m.name, m.args.size(), m.span);
      if (is(m.name, ir::TurtleAction::Push)) open.push_back(m.span);
      if (is(m.name, ir::TurtleAction::Pop)) {
        if (open.empty())
          ctx_.diagnostics.error(m.span, "']' without a matching '['");
        else
          open.pop_back();
      }
    }
    for (const Span& s : open) {
      Span end = modules.back().span;
      end.column += end.length;
      end.length = 0;
      ctx_.diagnostics.error(
          end, fmt::format("expected ']' to close '[' at line {}, column {}", s.line, s.column));
    }
  }

  void patterns(const std::vector<ast::Pattern>& ps) {
    for (const ast::Pattern& p : ps) use(p.name, p.formals.size(), p.span);
  }

  void production(const ast::Production& p) {
    for (const ast::Pattern& l : p.left)
      if (is_bracket(l.name))
        ctx_.diagnostics.error(l.span, fmt::format("a left context cannot contain '{}'", l.name));
    patterns(p.left);
    // cpfg's predecessors of several modules may start with a bracket.
    if (is_bracket(p.predecessor.name) && !(ctx_.cpfg && !p.predecessor_rest.empty()))
      ctx_.diagnostics.error(p.predecessor.span,
                             fmt::format("'{}' cannot be rewritten", p.predecessor.name));
    else
      use(p.predecessor.name, p.predecessor.formals.size(), p.predecessor.span);
    patterns(p.predecessor_rest);
    patterns(p.right);
    sequence(p.successor);
  }

 private:
  Context& ctx_;
};

}  // namespace

void modules(Context& ctx) {
  ModuleCheck check(ctx);
  for (const ast::Statement* st : ctx.statements)
    if (const auto* d = std::get_if<ast::ModuleDecl>(&st->body))
      for (const ast::Pattern& p : d->modules) check.declare(p);
  for (const ast::Statement* st : ctx.statements) {
    if (const auto* a = std::get_if<ast::Axiom>(&st->body)) {
      // After a syntax error the axiom may have lost modules that were written (a bad
      // name run such as "F2"): it is not reported as empty then.
      if (a->modules.empty()) {
        if (!ctx.syntax_errors) ctx.diagnostics.warning(st->span, "the axiom is empty");
      } else {
        check.sequence(a->modules);
      }
    }
    if (const auto* p = std::get_if<ast::Production>(&st->body)) check.production(*p);
  }
}

}  // namespace lsys::passes
