// A production compiled for the rewriter: its successor's symbols and constant parameters
// laid out once, the parameters computed per module decoded so that the simplest skip the
// stack machine, and the slots its context and predecessor formals take.
#pragma once

#include <optional>
#include <vector>

#include <fmt/format.h>

#include "eval.hpp"

namespace lsys::derive {

// A condition or probability that is one constant needs no evaluation.
inline std::optional<double> constant_of(const ir::Program& p, std::uint32_t e) {
  if (e == ir::kNoExpr) return std::nullopt;
  const ir::Expr& x = p.exprs[e];
  if (x.end - x.begin == 1 && p.code[x.begin].op == ir::Op::Const)
    return p.constants[p.code[x.begin].arg];
  return std::nullopt;
}

// A successor parameter computed per module. Expressions of the forms `x`, `x op c` and
// `c op x` (x a formal, c a constant, op one of + - * /) skip the stack machine.
struct Dynamic {
  std::uint32_t slot;  // index in the successor's parameters
  std::uint32_t expr;
  std::uint32_t module = 0;   // index in the successor's modules
  ir::Op op = ir::Op::Const;  // Const: general expression; Formal: plain copy; else binary
  bool constant_first = false;
  std::uint32_t formal = 0;
  double constant = 0;
};

inline Dynamic decode_dynamic(const ir::Program& p, std::uint32_t slot, std::uint32_t e) {
  Dynamic d{slot, e};
  const ir::Expr& x = p.exprs[e];
  const ir::Instr* c = p.code.data() + x.begin;
  std::uint32_t n = x.end - x.begin;
  if (n == 1 && c[0].op == ir::Op::Formal) {
    d.op = ir::Op::Formal;
    d.formal = c[0].arg;
  } else if (n == 3 && (c[2].op == ir::Op::Add || c[2].op == ir::Op::Sub ||
                        c[2].op == ir::Op::Mul || c[2].op == ir::Op::Div)) {
    if (c[0].op == ir::Op::Formal && c[1].op == ir::Op::Const) {
      d.op = c[2].op;
      d.formal = c[0].arg;
      d.constant = p.constants[c[1].arg];
    } else if (c[0].op == ir::Op::Const && c[1].op == ir::Op::Formal) {
      d.op = c[2].op;
      d.constant_first = true;
      d.formal = c[1].arg;
      d.constant = p.constants[c[0].arg];
    }
  }
  return d;
}

template <typename Sym>
struct CompiledRule {
  const ir::Rule* rule;
  std::optional<double> constant_probability;
  std::vector<Sym> symbols;      // the successor's symbols
  std::vector<double> params;    // its parameters, constants filled in
  std::vector<Dynamic> dynamic;  // the parameters computed per module
  std::vector<Sym> left, right;
  std::vector<std::uint32_t> left_slot, right_slot;  // first formal slot of each module
  std::uint32_t pred_slot = 0;
  bool random = false;
};

// Formals are laid out left context, predecessor, right context, each module's in order.
template <typename Sym>
CompiledRule<Sym> compile_rule(const ir::Program& p, const std::vector<std::uint32_t>& arity,
                               const ir::Rule& r) {
  CompiledRule<Sym> c;
  c.rule = &r;
  std::uint32_t slot = 0;
  for (ir::SymbolId s : r.left) {
    c.left.push_back(static_cast<Sym>(s));
    c.left_slot.push_back(slot);
    slot += arity[s];
  }
  c.pred_slot = slot;
  slot += arity[r.predecessor];
  for (ir::SymbolId s : r.right) {
    c.right.push_back(static_cast<Sym>(s));
    c.right_slot.push_back(slot);
    slot += arity[s];
  }
  for (const ir::SuccessorModule& m : r.successor) {
    const auto module = static_cast<std::uint32_t>(c.symbols.size());
    c.symbols.push_back(static_cast<Sym>(m.symbol));
    for (std::uint32_t e : m.args) {
      const ir::Expr& x = p.exprs[e];
      c.random = c.random || x.uses_random;
      bool is_const = x.end - x.begin == 1 && p.code[x.begin].op == ir::Op::Const;
      c.params.push_back(is_const ? p.constants[p.code[x.begin].arg] : 0.0);
      if (!is_const) {
        c.dynamic.push_back(decode_dynamic(p, static_cast<std::uint32_t>(c.params.size() - 1), e));
        c.dynamic.back().module = module;
      }
    }
  }
  for (std::uint32_t e : {r.condition, r.probability})
    if (e != ir::kNoExpr) c.random = c.random || p.exprs[e].uses_random;
  c.constant_probability = constant_of(p, r.probability);
  return c;
}

// Evaluates an expression of a production, naming the production in a DerivationError.
inline double eval_rule(const ir::Program& p, const ir::Rule& r, std::uint32_t e,
                        const double* formals, core::Random* rng) {
  try {
    return evaluate(p, p.exprs[e], formals, rng);
  } catch (const DerivationError& error) {
    throw DerivationError(fmt::format("the production at line {}: {}", r.line, error.what()));
  }
}

// The value of a successor parameter of production `r` for the module whose formals are given.
inline double compute(const ir::Program& p, const ir::Rule& r, const Dynamic& d,
                      const double* formals, core::Random* rng) {
  if (d.op == ir::Op::Const) return eval_rule(p, r, d.expr, formals, rng);
  double f = formals[d.formal];
  double a = d.constant_first ? d.constant : f, b = d.constant_first ? f : d.constant;
  switch (d.op) {
    case ir::Op::Formal: return f;
    case ir::Op::Add: return a + b;
    case ir::Op::Sub: return a - b;
    case ir::Op::Mul: return a * b;
    case ir::Op::Div: return a / b;
    default: return eval_rule(p, r, d.expr, formals, rng);
  }
}

}  // namespace lsys::derive
