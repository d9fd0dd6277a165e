// Constant folding of expressions over defines and tables, and the function table shared by
// the checks and the lowering.
#include <cmath>

#include <fmt/format.h>

#include "lsys/core/error.hpp"
#include "passes.hpp"

namespace lsys::passes {

namespace {
constexpr FunctionInfo kFunctions[] = {
    {"sin", ir::Function::Sin, 1},     {"cos", ir::Function::Cos, 1},
    {"tan", ir::Function::Tan, 1},     {"asin", ir::Function::Asin, 1},
    {"acos", ir::Function::Acos, 1},   {"atan", ir::Function::Atan, 1},
    {"atan2", ir::Function::Atan2, 2}, {"sqrt", ir::Function::Sqrt, 1},
    {"exp", ir::Function::Exp, 1},     {"log", ir::Function::Log, 1},
    {"abs", ir::Function::Abs, 1},     {"floor", ir::Function::Floor, 1},
    {"ceil", ir::Function::Ceil, 1},   {"min", ir::Function::Min, 2},
    {"max", ir::Function::Max, 2},     {"clamp", ir::Function::Clamp, 3},
};
}  // namespace

const FunctionInfo* find_function(std::string_view name) {
  for (const FunctionInfo& f : kFunctions)
    if (f.name == name) return &f;
  return nullptr;
}

namespace {

// A name: a define, pi, or an error (a table named without an index, an unknown name).
std::optional<double> fold_variable(const ast::Expr& e, const Context& ctx, std::string_view what) {
  if (auto it = ctx.defines.find(e.text); it != ctx.defines.end()) return it->second;
  if (e.text == "pi") return M_PI;
  if (ctx.unresolved.count(e.text) != 0) return std::nullopt;
  if (ctx.tables.count(e.text) != 0)
    ctx.diagnostics.error(e.span,
                          fmt::format("'{}' is a table: index it as {}[i]", e.text, e.text));
  else
    ctx.diagnostics.error(e.span, fmt::format("unknown name '{}' in {}", e.text, what));
  return std::nullopt;
}

// `table[i]`: the entry at the floor of i, which must be in range.
std::optional<double> fold_index(const ast::Expr& e, const Context& ctx, std::string_view what) {
  auto it = ctx.tables.find(e.text);
  std::optional<double> i = fold(e.args[0], ctx, what);
  if (it == ctx.tables.end()) {
    if (ctx.unresolved.count(e.text) == 0)
      ctx.diagnostics.error(e.span, fmt::format("unknown table '{}'", e.text));
    return std::nullopt;
  }
  if (!i) return std::nullopt;
  const auto& values = ctx.table_values[it->second];
  double k = std::floor(*i);
  if (!(k >= 0 && k < static_cast<double>(values.size()))) {
    ctx.diagnostics.error(e.args[0].span, fmt::format("index {} is out of range of table '{}' "
                                                      "({} {})",
                                                      *i, e.text, values.size(),
                                                      values.size() == 1 ? "entry" : "entries"));
    return std::nullopt;
  }
  return values[static_cast<std::size_t>(k)];
}

// A call of a built-in function with the right number of constant arguments; no random draw.
std::optional<double> fold_call(const ast::Expr& e, const Context& ctx, std::string_view what) {
  if (e.text == "rand" || e.text == "nrand") {
    ctx.diagnostics.error(e.span, fmt::format("'{}' cannot be used in {}: random draws belong "
                                              "in productions",
                                              e.text, what));
    return std::nullopt;
  }
  const FunctionInfo* f = find_function(e.text);
  if (!f) {
    ctx.diagnostics.error(e.span, fmt::format("unknown function '{}'", e.text));
    return std::nullopt;
  }
  if (e.args.size() != f->arity) {
    ctx.diagnostics.error(e.span, fmt::format("'{}' takes {} argument{}, found {}", e.text,
                                              f->arity, f->arity == 1 ? "" : "s", e.args.size()));
    return std::nullopt;
  }
  double a[3] = {0, 0, 0};
  bool ok = true;
  for (std::size_t i = 0; i < e.args.size(); ++i) {
    std::optional<double> v = fold(e.args[i], ctx, what);
    if (v) a[i] = *v;
    ok = ok && v.has_value();
  }
  if (!ok) return std::nullopt;
  return ir::apply(f->function, a);
}

}  // namespace

std::optional<double> fold(const ast::Expr& e, const Context& ctx, std::string_view what) {
  using K = ast::Expr::Kind;
  auto sub = [&](std::size_t i) { return fold(e.args[i], ctx, what); };
  switch (e.kind) {
    case K::Number: return e.number;
    case K::Variable: return fold_variable(e, ctx, what);
    case K::Index: return fold_index(e, ctx, what);
    case K::Call: return fold_call(e, ctx, what);
    case K::Unary: {
      std::optional<double> v = sub(0);
      if (!v) return std::nullopt;
      return e.text == "-" ? -*v : static_cast<double>(*v == 0);
    }
    case K::Binary: {
      // && and || short-circuit, as the runtime evaluates them.
      std::optional<double> l = sub(0);
      if (l && e.text == "&&" && *l == 0) return 0.0;
      if (l && e.text == "||" && *l != 0) return 1.0;
      std::optional<double> r = sub(1);
      if (!l || !r) return std::nullopt;
      // cpfg divides by 1 where it would divide by 0, and its '%' is on integers.
      if (ctx.cpfg && e.text == "/" && *r == 0) return *l;
      if (ctx.cpfg && e.text == "%") {
        if (std::trunc(*r) == 0) {
          ctx.diagnostics.error(e.span, "a remainder of division by 0");
          return std::nullopt;
        }
        return std::fmod(std::trunc(*l), std::trunc(*r));
      }
      return binary(e.text, *l, *r);
    }
    case K::Conditional: {
      std::optional<double> c = sub(0);
      if (!c) return std::nullopt;
      return sub(*c != 0 ? 1 : 2);
    }
    case K::String:
      ctx.diagnostics.error(e.span, fmt::format("a string cannot be used in {}", what));
      return std::nullopt;
  }
  return std::nullopt;
}

double binary(std::string_view op, double l, double r) {
  if (op == "+") return l + r;
  if (op == "-") return l - r;
  if (op == "*") return l * r;
  if (op == "/") return l / r;
  if (op == "%") return std::fmod(l, r);
  if (op == "^") return std::pow(l, r);
  if (op == "<") return l < r;
  if (op == "<=") return l <= r;
  if (op == ">") return l > r;
  if (op == ">=") return l >= r;
  if (op == "==") return l == r;
  if (op == "!=") return l != r;
  if (op == "&&") return (l != 0) && (r != 0);
  if (op == "||") return (l != 0) || (r != 0);
  throw core::InternalError(fmt::format("unknown operator '{}'", op));
}

}  // namespace lsys::passes
