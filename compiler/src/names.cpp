// Pass "names": formals, variables, tables and functions of every expression.
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "passes.hpp"

namespace lsys::passes {

namespace {

using Formals = std::set<std::string, std::less<>>;

// The array of cpfg's Define: block of this name, or null.
const ast::ArrayDecl* array_of(const Context& ctx, std::string_view name) {
  if (!ctx.blocks) return nullptr;
  for (const ast::ArrayDecl& a : ctx.blocks->arrays)
    if (a.name == name) return &a;
  return nullptr;
}

// An array's element `name[i]...`: declared, with as many subscripts as sizes.
void check_element(std::string_view name, std::size_t subscripts, Span at, Context& ctx) {
  const ast::ArrayDecl* a = array_of(ctx, name);
  if (a == nullptr)
    ctx.diagnostics.error(at, fmt::format("'{}' is not an array of 'Define:'", name));
  else if (a->dimensions.size() != subscripts)
    ctx.diagnostics.error(
        at, fmt::format("array '{}' has {} dimension{}, given {} subscript{}", name,
                        a->dimensions.size(), a->dimensions.size() == 1 ? "" : "s", subscripts,
                        subscripts == 1 ? "" : "s"));
}

void check(const ast::Expr& e, const Formals& formals, Context& ctx);

// fopen("name", "mode"); fprintf(file, "format", values...) with at most 20; fscanf(file,
// "format", &variable...) with at most 10; fclose(file), fflush(file).
void check_file_call(const ast::Expr& e, const Formals& formals, Context& ctx) {
  using K = ast::Expr::Kind;
  const auto is_string = [&](std::size_t i) {
    return i < e.args.size() && e.args[i].kind == K::String;
  };
  if (e.text == "fopen") {
    if (e.args.size() != 2 || !is_string(0) || !is_string(1))
      ctx.diagnostics.error(e.span, "fopen takes a file name and a mode, two strings");
    return;
  }
  if (e.args.empty() || e.args[0].kind == K::String) {
    ctx.diagnostics.error(e.span, fmt::format("{}'s first argument is a file fopen gave", e.text));
    return;
  }
  if (e.text == "fclose" || e.text == "fflush") {
    if (e.args.size() != 1)
      ctx.diagnostics.error(e.span, fmt::format("{} takes one argument, a file", e.text));
    check(e.args[0], formals, ctx);
    return;
  }
  const bool scan = e.text == "fscanf";
  if (!is_string(1))
    ctx.diagnostics.error(e.span,
                          fmt::format("{}'s second argument is its format, a string", e.text));
  if (e.args.size() > (scan ? 12u : 22u))
    ctx.diagnostics.error(
        e.span, scan ? "fscanf reads at most 10 values" : "fprintf prints at most 20 values");
  check(e.args[0], formals, ctx);
  for (std::size_t i = 2; i < e.args.size(); ++i) {
    const ast::Expr& a = e.args[i];
    if (!scan) {
      if (a.kind == K::String)
        ctx.diagnostics.error(a.span, "fprintf prints numbers after its format");
      check(a, formals, ctx);
      continue;
    }
    const bool address = a.kind == K::Unary && a.text == "&";
    const K what = address ? a.args[0].kind : K::Number;
    if (what != K::Variable && what != K::Index) {
      ctx.diagnostics.error(a.span, "fscanf reads into addresses of variables (&name, &a[i])");
    } else if (formals.count(a.args[0].text) != 0) {
      ctx.diagnostics.error(a.span, "fscanf reads into variables, not a production's parameters");
    } else if (what == K::Index) {
      check_element(a.args[0].text, a.args[0].args.size(), a.args[0].span, ctx);
      for (const ast::Expr& subscript : a.args[0].args) check(subscript, formals, ctx);
    }
  }
}

void check(const ast::Expr& e, const Formals& formals, Context& ctx) {
  using K = ast::Expr::Kind;
  if (ctx.cpfg && e.kind == K::Call && is_file_call(e.text)) {
    check_file_call(e, formals, ctx);
    return;
  }
  for (const ast::Expr& a : e.args) check(a, formals, ctx);
  switch (e.kind) {
    case K::Variable:
      if (ctx.cpfg && formals.count(e.text) == 0 && array_of(ctx, e.text) != nullptr)
        ctx.diagnostics.error(e.span, fmt::format("'{}' is an array: give its subscripts", e.text));
      // In cpfg any other name is a variable.
      if (!ctx.cpfg && formals.count(e.text) == 0 && ctx.defines.count(e.text) == 0 &&
          e.text != "pi" && ctx.unresolved.count(e.text) == 0) {
        if (ctx.tables.count(e.text) != 0)
          ctx.diagnostics.error(e.span,
                                fmt::format("'{}' is a table: index it as {}[i]", e.text, e.text));
        else
          ctx.diagnostics.error(e.span, fmt::format("unknown name '{}'", e.text));
      }
      break;
    case K::Index:
      if (ctx.cpfg) {
        check_element(e.text, e.args.size(), e.span, ctx);
        break;
      }
      if (ctx.tables.count(e.text) == 0 && ctx.unresolved.count(e.text) == 0)
        ctx.diagnostics.error(e.span, fmt::format("unknown table '{}'", e.text));
      break;
    case K::Unary:
      if (e.text == "&")
        ctx.diagnostics.error(e.span, "'&' (an address) is only an argument of fscanf");
      break;
    case K::Call: {
      std::uint32_t arity = 0;
      if (ctx.cpfg && e.text == "printf") {
        if (e.args.empty() || e.args[0].kind != ast::Expr::Kind::String)
          ctx.diagnostics.error(e.span, "printf's first argument is its format, a string");
        if (e.args.size() > 21) ctx.diagnostics.error(e.span, "printf prints at most 20 values");
        for (std::size_t i = 1; i < e.args.size(); ++i)
          if (e.args[i].kind == ast::Expr::Kind::String)
            ctx.diagnostics.error(e.args[i].span, "printf prints numbers after its format");
        break;
      }
      if (e.text == "rand" || e.text == "nrand" || (ctx.cpfg && has_effect(e.text))) {
        arity = e.text == "srand" || e.text == "curveGAL" || e.text == "stop" ? 1 : 2;
      } else if (const FunctionInfo* f = find_function(e.text)) {
        arity = f->arity;
      } else {
        ctx.diagnostics.error(e.span, fmt::format("unknown function '{}'", e.text));
        break;
      }
      if (e.args.size() != arity)
        ctx.diagnostics.error(e.span, fmt::format("'{}' takes {} argument{}, found {}", e.text,
                                                  arity, arity == 1 ? "" : "s", e.args.size()));
      break;
    }
    case K::String:
      if (!ctx.cpfg) ctx.diagnostics.error(e.span, "a string cannot be used here");
      break;
    default: break;
  }
}

void collect(const std::vector<ast::Pattern>& ps, Formals& formals, Context& ctx) {
  for (const ast::Pattern& p : ps)
    for (const ast::Formal& f : p.formals)
      if (!formals.insert(f.name).second)
        ctx.diagnostics.error(f.span, fmt::format("duplicate parameter '{}'", f.name));
}

void check(const std::vector<ast::Code>& block, const Formals& formals, Context& ctx) {
  for (const ast::Code& c : block) {
    if (c.kind == ast::Code::Kind::Assign && !c.target_index.empty())
      check_element(c.target, c.target_index.size(), c.span, ctx);
    else if (c.kind == ast::Code::Kind::Assign && array_of(ctx, c.target) != nullptr)
      ctx.diagnostics.error(c.span, fmt::format("'{}' is an array: give its subscripts", c.target));
    for (const ast::Expr& i : c.target_index) check(i, formals, ctx);
    check(c.value, formals, ctx);
    check(c.body, formals, ctx);
    check(c.otherwise, formals, ctx);
  }
}

// Whether an expression reads a name that is not a formal (a cpfg variable) or draws.
bool reads_state(const ast::Expr& e) {
  if (e.kind == ast::Expr::Kind::Variable || e.kind == ast::Expr::Kind::Index) return true;
  if (e.kind == ast::Expr::Kind::Call && has_effect(e.text)) return true;
  for (const ast::Expr& a : e.args)
    if (reads_state(a)) return true;
  return false;
}

}  // namespace

bool axiom_reads_state(const Context& ctx) {
  if (!ctx.cpfg || !ctx.axiom) return false;
  for (const ast::Module& m : ctx.axiom->modules)
    for (const ast::Expr& a : m.args)
      if (reads_state(a)) return true;
  return false;
}

void names(Context& ctx) {
  if (ctx.blocks) {
    for (const auto* b :
         {&ctx.blocks->start, &ctx.blocks->end, &ctx.blocks->start_each, &ctx.blocks->end_each})
      check(*b, {}, ctx);
    std::set<std::string, std::less<>> seen;
    for (const ast::ArrayDecl& a : ctx.blocks->arrays) {
      if (!seen.insert(a.name).second)
        ctx.diagnostics.error(a.span, fmt::format("array '{}' is declared twice", a.name));
      for (const ast::Expr& d : a.dimensions) {
        const std::optional<double> v = fold(d, ctx, "an array's size");
        if (v && !(*v >= 1 && *v <= 1e7))
          ctx.diagnostics.error(d.span,
                                fmt::format("an array's size is 1 to 10000000, not {}", *v));
      }
      for (const ast::Expr& v : a.values) check(v, {}, ctx);
    }
  }
  if (ctx.axiom && axiom_reads_state(ctx))
    for (const ast::Module& m : ctx.axiom->modules)
      for (const ast::Expr& a : m.args) check(a, {}, ctx);
  if (ctx.axiom && !axiom_reads_state(ctx))
    for (const ast::Module& m : ctx.axiom->modules)
      for (const ast::Expr& a : m.args)
        if (const std::optional<double> v = fold(a, ctx, "the axiom"); v && !std::isfinite(*v))
          ctx.diagnostics.error(a.span,
                                fmt::format("the axiom's parameter is not finite ({})", *v));
  for (const ProductionRef& ref : ctx.productions) {
    const ast::Production& p = *ref.production;
    Formals formals;
    collect(p.left, formals, ctx);
    collect({p.predecessor}, formals, ctx);
    collect(p.predecessor_rest, formals, ctx);
    collect(p.right, formals, ctx);
    check(p.before, formals, ctx);
    check(p.after, formals, ctx);
    if (p.condition) check(*p.condition, formals, ctx);
    if (p.probability) check(*p.probability, formals, ctx);
    for (const ast::Module& m : p.successor)
      for (const ast::Expr& a : m.args) check(a, formals, ctx);
  }
}

}  // namespace lsys::passes
