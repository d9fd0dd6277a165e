// One parallel rewriting step of a rule set over a module string (productions,
// decomposition or interpretation rules alike).
#pragma once

#include <algorithm>
#include <cstring>
#include <optional>
#include <vector>

#include <fmt/format.h>

#include "eval.hpp"
#include "lsys/derive/derive.hpp"
#include "lsys/core/parallel.hpp"
#include "lsys/core/random.hpp"

namespace lsys::derive {

struct StepLimits {
  std::uint64_t max_modules;
  std::uint64_t max_bytes;  // of the two live strings
  unsigned threads;
};

// memcpy of n elements; an empty successor or parameter list may have no buffer at all.
template <typename T>
inline void copy(T* to, const T* from, std::size_t n) {
  if (n) std::memcpy(to, from, n * sizeof(T));
}

template <typename Sym>
class Rewriter {
 public:
  Rewriter(const ir::Program& p, const ir::RuleSet& set) : p_(p), set_(set) {
    const std::size_t n = p.symbols.size();
    arity_.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      arity_[s] = p.symbols[s].arity;
      parametric_ = parametric_ || arity_[s] > 0;
    }
    skipped_.assign(p.skipped_in_context.begin(), p.skipped_in_context.end());
    lb_ = static_cast<Sym>(p.left_bracket);
    rb_ = static_cast<Sym>(p.right_bracket);
    for (const ir::Rule& r : set.rules) rules_.push_back(compile(r));
    kind_.assign(n, Kind::Identity);
    draws_.assign(n, {});
    draw_total_.assign(n, 0);
    fixed_rule_.assign(n, 0);
    size_modules_.assign(n, 1);
    size_params_.assign(arity_.begin(), arity_.end());
    for (std::size_t s = 0; s < n; ++s) {
      const auto& list = set.by_symbol[s];
      if (list.empty()) continue;
      const ir::Rule& r = set.rules[list.front()];
      bool simple = list.size() == 1 && r.left.empty() && r.right.empty() &&
                    r.condition == ir::kNoExpr && r.probability == ir::kNoExpr;
      kind_[s] = simple ? Kind::Fixed : Kind::General;
      if (!simple && drawable(list)) {
        kind_[s] = Kind::Draw;
        for (std::uint32_t k : list) {
          double w = *constant_of(p_, set.rules[k].probability);
          draws_[s].push_back({w > 0 ? w : 0, k});
          draw_total_[s] += w > 0 ? w : 0;
        }
      }
      if (simple) {
        fixed_rule_[s] = list.front();
        size_modules_[s] = rules_[list.front()].symbols.size();
        size_params_[s] = rules_[list.front()].params.size();
      }
      for (std::uint32_t k : list)
        max_formals_ = std::max<std::size_t>(max_formals_, set.rules[k].formal_count);
    }
    for (const Compiled& c : rules_)
      if (std::find(c.symbols.begin(), c.symbols.end(), static_cast<Sym>(p.cut)) != c.symbols.end())
        may_cut_ = true;
    for (const ir::Expr& x : p.exprs)
      if (x.stack > kMaxStack)
        throw DerivationError("an expression is too deeply nested to evaluate");
  }

  bool has_rules() const { return !set_.rules.empty(); }

  // Rewrites `in` once. `applied` receives the number of modules that a rule rewrote.
  ModuleString<Sym> step(const ModuleString<Sym>& in, std::uint32_t step, std::uint64_t seed,
                         const StepLimits& limits, std::uint64_t& applied,
                         std::uint64_t& peak_bytes) const {
    const std::size_t n = in.size();
    // Chunks start on checkpoints; aim for a few per thread.
    std::size_t per = kCheckpoint;
    if (limits.threads > 1) {
      std::size_t want = n / (limits.threads * 4) + 1;
      per = std::max<std::size_t>(kCheckpoint * 4,
                                  (want + kCheckpoint - 1) / kCheckpoint * kCheckpoint);
    } else {
      per = std::max<std::size_t>(n, 1);
    }
    const std::size_t chunks = std::max<std::size_t>(1, (n + per - 1) / per);
    std::vector<Counts> counts(chunks);
    auto begin_of = [&](std::size_t c) { return std::min(n, c * per); };
    auto param_of = [&](std::size_t c) -> std::uint64_t {
      std::size_t m = begin_of(c);
      if (!parametric_ || m >= n) return m >= n ? in.params.size() : 0;
      return in.checkpoints[m / kCheckpoint];
    };
    try {
      core::parallel_for(limits.threads, chunks, [&](std::size_t c) {
        counts[c] = size_chunk(in, begin_of(c), begin_of(c + 1), param_of(c), step, seed);
      });
    } catch (const DerivationError& e) {
      throw DerivationError(fmt::format("derivation step {}: {}", step, e.what()));
    }
    std::vector<std::uint64_t> om(chunks + 1, 0), op(chunks + 1, 0);
    applied = 0;
    for (std::size_t c = 0; c < chunks; ++c) {
      om[c + 1] = om[c] + counts[c].modules;
      op[c + 1] = op[c] + counts[c].params;
      applied += counts[c].applied;
    }
    const std::uint64_t total = om[chunks];
    if (total > limits.max_modules)
      throw DerivationError(fmt::format(
          "derivation step {} would make {} modules, over the limit of {} (raise it with "
          "--max-modules)",
          step, total, limits.max_modules));
    const std::uint64_t need = in.bytes() + total * sizeof(Sym) + op[chunks] * sizeof(double) +
                               (parametric_ ? (total / kCheckpoint + 1) * 8 : 0);
    if (need > limits.max_bytes)
      throw DerivationError(fmt::format(
          "derivation step {} would need {} MiB for its strings ({} modules), over the memory "
          "limit of {} MiB",
          step, need >> 20, total, limits.max_bytes >> 20));
    ModuleString<Sym> out;
    out.symbols = Buffer<Sym>(total);
    out.params = Buffer<double>(op[chunks]);
    if (parametric_) out.checkpoints = Buffer<std::uint64_t>(total / kCheckpoint + 1);
    peak_bytes = std::max<std::uint64_t>(peak_bytes, in.bytes() + out.bytes());
    try {
      core::parallel_for(limits.threads, chunks, [&](std::size_t c) {
        write_chunk(in, begin_of(c), begin_of(c + 1), param_of(c), step, seed,
                    out.symbols.data() + om[c], out.params.data() + op[c]);
        if (parametric_) checkpoint(out, om[c], om[c + 1], op[c]);
      });
    } catch (const DerivationError& e) {
      throw DerivationError(fmt::format("derivation step {}: {}", step, e.what()));
    }
    if (may_cut_) cut(out);
    return out;
  }

  // The param offsets of checkpoints of modules [from, to), whose first has param `param`.
  void checkpoint(ModuleString<Sym>& s, std::uint64_t from, std::uint64_t to,
                  std::uint64_t param) const {
    std::uint64_t k = (from + kCheckpoint - 1) / kCheckpoint;
    std::uint64_t m = from;
    const Sym* sym = s.symbols.data();
    for (; k * kCheckpoint < to; ++k) {
      for (; m < k * kCheckpoint; ++m) param += arity_[sym[m]];
      s.checkpoints[k] = param;
    }
  }

 private:
  // Identity: no rule. Fixed: one context-free, unconditional, certain rule. Draw: only
  // context-free, unconditional rules with constant probabilities. General: the rest.
  enum class Kind : std::uint8_t { Identity, Fixed, Draw, General };

  struct Weighted {
    double weight;
    std::uint32_t rule;
  };

  bool drawable(const std::vector<std::uint32_t>& list) const {
    for (std::uint32_t k : list) {
      const ir::Rule& r = set_.rules[k];
      if (!r.left.empty() || !r.right.empty() || r.condition != ir::kNoExpr ||
          !constant_of(p_, r.probability))
        return false;
    }
    return true;
  }

  // The rule drawn for module i of a Draw symbol: the same draw as choose() makes, from the
  // module's own random stream, or -1 when every weight is 0.
  std::ptrdiff_t draw(Sym s, core::Random& rng) const {
    const double total = draw_total_[s];
    if (total <= 0) return -1;
    double u = rng.uniform() * total;
    std::ptrdiff_t pick = -1;
    for (const Weighted& w : draws_[s]) {
      if (w.weight <= 0) continue;
      pick = w.rule;
      if (u < w.weight) break;
      u -= w.weight;
    }
    return pick;
  }

  struct Counts {
    std::uint64_t modules = 0, params = 0, applied = 0;
  };

  struct Compiled;

  // A successor parameter computed per module. Expressions of the forms `x`, `x op c` and
  // `c op x` (x a formal, c a constant, op one of + - * /) skip the stack machine.
  struct Dynamic {
    std::uint32_t slot;  // index in the successor's parameters
    std::uint32_t expr;
    ir::Op op = ir::Op::Const;  // Const: general expression; Formal: plain copy; else binary
    bool constant_first = false;
    std::uint32_t formal = 0;
    double constant = 0;
  };

  Dynamic decode(std::uint32_t slot, std::uint32_t e) const {
    Dynamic d{slot, e};
    const ir::Expr& x = p_.exprs[e];
    const ir::Instr* c = p_.code.data() + x.begin;
    std::uint32_t n = x.end - x.begin;
    if (n == 1 && c[0].op == ir::Op::Formal) {
      d.op = ir::Op::Formal;
      d.formal = c[0].arg;
    } else if (n == 3 && (c[2].op == ir::Op::Add || c[2].op == ir::Op::Sub ||
                          c[2].op == ir::Op::Mul || c[2].op == ir::Op::Div)) {
      if (c[0].op == ir::Op::Formal && c[1].op == ir::Op::Const) {
        d.op = c[2].op;
        d.formal = c[0].arg;
        d.constant = p_.constants[c[1].arg];
      } else if (c[0].op == ir::Op::Const && c[1].op == ir::Op::Formal) {
        d.op = c[2].op;
        d.constant_first = true;
        d.formal = c[1].arg;
        d.constant = p_.constants[c[0].arg];
      }
    }
    return d;
  }

  double compute(const Compiled& c, const Dynamic& d, const double* formals, core::Random* rng) const {
    if (d.op == ir::Op::Const) return eval_rule(c, d.expr, formals, rng);
    double f = formals[d.formal];
    double a = d.constant_first ? d.constant : f, b = d.constant_first ? f : d.constant;
    switch (d.op) {
      case ir::Op::Formal: return f;
      case ir::Op::Add: return a + b;
      case ir::Op::Sub: return a - b;
      case ir::Op::Mul: return a * b;
      case ir::Op::Div: return a / b;
      default: return eval_rule(c, d.expr, formals, rng);
    }
  }

  // A condition or probability that is one constant needs no evaluation.
  static std::optional<double> constant_of(const ir::Program& p, std::uint32_t e) {
    if (e == ir::kNoExpr) return std::nullopt;
    const ir::Expr& x = p.exprs[e];
    if (x.end - x.begin == 1 && p.code[x.begin].op == ir::Op::Const)
      return p.constants[p.code[x.begin].arg];
    return std::nullopt;
  }

  struct Compiled {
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

  Compiled compile(const ir::Rule& r) const {
    Compiled c;
    c.rule = &r;
    std::uint32_t slot = 0;
    for (ir::SymbolId s : r.left) {
      c.left.push_back(static_cast<Sym>(s));
      c.left_slot.push_back(slot);
      slot += arity_[s];
    }
    c.pred_slot = slot;
    slot += arity_[r.predecessor];
    for (ir::SymbolId s : r.right) {
      c.right.push_back(static_cast<Sym>(s));
      c.right_slot.push_back(slot);
      slot += arity_[s];
    }
    for (const ir::SuccessorModule& m : r.successor) {
      c.symbols.push_back(static_cast<Sym>(m.symbol));
      for (std::uint32_t e : m.args) {
        const ir::Expr& x = p_.exprs[e];
        c.random = c.random || x.uses_random;
        bool is_const = x.end - x.begin == 1 && p_.code[x.begin].op == ir::Op::Const;
        c.params.push_back(is_const ? p_.constants[p_.code[x.begin].arg] : 0.0);
        if (!is_const)
          c.dynamic.push_back(decode(static_cast<std::uint32_t>(c.params.size() - 1), e));
      }
    }
    for (std::uint32_t e : {r.condition, r.probability})
      if (e != ir::kNoExpr) c.random = c.random || p_.exprs[e].uses_random;
    c.constant_probability = constant_of(p_, r.probability);
    return c;
  }

  // Left context: see LANGUAGE.md. `pj` is the param offset just past module j.
  bool match_left(const Compiled& c, const Sym* S, const double* P, std::size_t i, std::uint64_t po,
                  double* formals) const {
    std::ptrdiff_t j = static_cast<std::ptrdiff_t>(i) - 1;
    std::uint64_t pj = po;
    for (std::ptrdiff_t k = static_cast<std::ptrdiff_t>(c.left.size()) - 1; k >= 0;) {
      if (j < 0) return false;
      Sym s = S[j];
      if (s == rb_) {
        int depth = 0;
        for (;; --j) {
          if (j < 0) return false;
          Sym t = S[j];
          pj -= arity_[t];
          if (t == rb_) ++depth;
          if (t == lb_ && --depth == 0) break;
        }
        --j;
        continue;
      }
      if (s == lb_ || skipped_[s]) {
        pj -= arity_[s];
        --j;
        continue;
      }
      if (s != c.left[k]) return false;
      std::uint32_t a = arity_[s];
      pj -= a;
      std::copy(P + pj, P + pj + a, formals + c.left_slot[k]);
      --j;
      --k;
    }
    return true;
  }

  // Skips a branch starting at S[j] == '['; returns the index past its ']' (or n).
  std::size_t skip_branch(const Sym* S, std::size_t n, std::size_t j, std::uint64_t& pj) const {
    int depth = 0;
    for (; j < n; ++j) {
      Sym t = S[j];
      pj += arity_[t];
      if (t == lb_) ++depth;
      if (t == rb_ && --depth == 0) return j + 1;
    }
    return n;
  }

  bool match_right(const Compiled& c, const Sym* S, const double* P, std::size_t n, std::size_t i,
                   std::uint64_t po, double* formals) const {
    std::size_t j = i + 1;
    std::uint64_t pj = po + arity_[S[i]];
    for (std::size_t k = 0; k < c.right.size(); ++k) {
      Sym r = c.right[k];
      if (r == lb_) {
        while (j < n && skipped_[S[j]]) pj += arity_[S[j++]];
        if (j >= n || S[j] != lb_) return false;
        ++j;
        continue;
      }
      if (r == rb_) {
        int depth = 0;
        for (;; ++j) {
          if (j >= n) return false;
          Sym t = S[j];
          if (t == rb_ && depth-- == 0) break;
          if (t == lb_) ++depth;
          pj += arity_[t];
        }
        ++j;
        continue;
      }
      for (;;) {
        if (j >= n) return false;
        Sym t = S[j];
        if (t == lb_) {
          j = skip_branch(S, n, j, pj);
          continue;
        }
        if (t == rb_) return false;
        if (skipped_[t]) {
          pj += arity_[t];
          ++j;
          continue;
        }
        break;
      }
      if (S[j] != r) return false;
      std::uint32_t a = arity_[r];
      std::copy(P + pj, P + pj + a, formals + c.right_slot[k]);
      pj += a;
      ++j;
    }
    return true;
  }

  // Whether rule k applies to module i; fills `formals`.
  bool applies(const Compiled& c, const Sym* S, const double* P, std::size_t n, std::size_t i,
               std::uint64_t po, double* formals, core::Random& rng) const {
    if (!c.left.empty() && !match_left(c, S, P, i, po, formals)) return false;
    if (!c.right.empty() && !match_right(c, S, P, n, i, po, formals)) return false;
    std::copy(P + po, P + po + arity_[S[i]], formals + c.pred_slot);
    if (c.rule->condition != ir::kNoExpr && eval_rule(c, c.rule->condition, formals, &rng) == 0)
      return false;
    return true;
  }

  // The rule that rewrites module i (first match; a draw among the applicable stochastic
  // ones), or -1. `formals` holds the chosen rule's formals.
  std::ptrdiff_t choose(const ModuleString<Sym>& in, std::size_t i, std::uint64_t po,
                        double* formals, core::Random& rng) const {
    const Sym* S = in.symbols.data();
    const double* P = in.params.data();
    const std::size_t n = in.size();
    const auto& list = set_.by_symbol[S[i]];
    for (std::size_t a = 0; a < list.size(); ++a) {
      const Compiled& c = rules_[list[a]];
      if (!applies(c, S, P, n, i, po, formals, rng)) continue;
      if (c.rule->probability == ir::kNoExpr) return list[a];
      // A draw among every applicable production that carries a probability.
      double weights_buffer[64];
      std::vector<double> weights_heap;
      double* weights = weights_buffer;
      if (list.size() > 64) {
        weights_heap.resize(list.size());
        weights = weights_heap.data();
      }
      double total = 0;
      for (std::size_t b = a; b < list.size(); ++b) {
        weights[b] = 0;
        const Compiled& d = rules_[list[b]];
        if (d.rule->probability == ir::kNoExpr) continue;
        if (b != a && !applies(d, S, P, n, i, po, formals, rng)) continue;
        double w = d.constant_probability ? *d.constant_probability
                                          : eval_rule(d, d.rule->probability, formals, &rng);
        weights[b] = w > 0 ? w : 0;
        total += weights[b];
      }
      if (total <= 0) return -1;
      double u = rng.uniform() * total;
      std::size_t pick = a;
      for (std::size_t b = a; b < list.size(); ++b) {
        if (weights[b] <= 0) continue;
        pick = b;
        if (u < weights[b]) break;
        u -= weights[b];
      }
      // Re-bind the formals of the chosen production (the loop above overwrote them).
      if (!applies(rules_[list[pick]], S, P, n, i, po, formals, rng)) return -1;
      return list[pick];
    }
    return -1;
  }

  Counts size_chunk(const ModuleString<Sym>& in, std::size_t begin, std::size_t end,
                    std::uint64_t po, std::uint32_t step, std::uint64_t seed) const {
    Counts out;
    const Sym* S = in.symbols.data();
    std::vector<double> formals(max_formals_ + 1);
    for (std::size_t i = begin; i < end; ++i) {
      Sym s = S[i];
      if (kind_[s] == Kind::Identity || kind_[s] == Kind::Fixed) {
        out.modules += size_modules_[s];
        out.params += size_params_[s];
        out.applied += kind_[s] == Kind::Fixed;
      } else {
        core::Random rng(seed, step, i);
        std::ptrdiff_t r =
            kind_[s] == Kind::Draw ? draw(s, rng) : choose(in, i, po, formals.data(), rng);
        if (r < 0) {
          out.modules += 1;
          out.params += arity_[s];
        } else {
          out.modules += rules_[r].symbols.size();
          out.params += rules_[r].params.size();
          ++out.applied;
        }
      }
      po += arity_[s];
    }
    return out;
  }

  void emit(const Compiled& c, const double* formals, core::Random* rng, Sym*& os, double*& opar) const {
    copy(os, c.symbols.data(), c.symbols.size());
    os += c.symbols.size();
    if (!c.params.empty()) {
      copy(opar, c.params.data(), c.params.size());
      for (const Dynamic& d : c.dynamic) opar[d.slot] = compute(c, d, formals, rng);
      opar += c.params.size();
    }
  }

  void write_chunk(const ModuleString<Sym>& in, std::size_t begin, std::size_t end,
                   std::uint64_t po, std::uint32_t step, std::uint64_t seed, Sym* os,
                   double* opar) const {
    const Sym* S = in.symbols.data();
    const double* P = in.params.data();
    std::vector<double> formals(max_formals_ + 1);
    std::size_t i = begin;
    while (i < end) {
      Sym s = S[i];
      switch (kind_[s]) {
        case Kind::Identity: {
          std::size_t j = i;
          std::uint64_t pp = po;
          while (j < end && kind_[S[j]] == Kind::Identity) pp += arity_[S[j++]];
          copy(os, S + i, j - i);
          os += j - i;
          if (pp > po) {
            copy(opar, P + po, pp - po);
            opar += pp - po;
          }
          i = j;
          po = pp;
          continue;
        }
        case Kind::Fixed: {
          const Compiled& c = rules_[fixed_rule_[s]];
          if (c.random) {
            core::Random rng(seed, step, i);
            emit(c, P + po, &rng, os, opar);
          } else if (!c.dynamic.empty()) {
            emit(c, P + po, nullptr, os, opar);
          } else {
            copy(os, c.symbols.data(), c.symbols.size());
            os += c.symbols.size();
            if (!c.params.empty()) {
              copy(opar, c.params.data(), c.params.size());
              opar += c.params.size();
            }
          }
          break;
        }
        case Kind::Draw:
        case Kind::General: {
          core::Random rng(seed, step, i);
          std::ptrdiff_t r =
              kind_[s] == Kind::Draw ? draw(s, rng) : choose(in, i, po, formals.data(), rng);
          if (r < 0) {
            *os++ = s;
            copy(opar, P + po, arity_[s]);
            opar += arity_[s];
          } else {
            emit(rules_[r], kind_[s] == Kind::Draw ? P + po : formals.data(), &rng, os, opar);
          }
          break;
        }
      }
      po += arity_[s];
      ++i;
    }
  }

  // Evaluates an expression of a production, naming the production in a DerivationError.
  double eval_rule(const Compiled& c, std::uint32_t e, const double* formals, core::Random* rng) const {
    try {
      return evaluate(p_, p_.exprs[e], formals, rng);
    } catch (const DerivationError& error) {
      throw DerivationError(
          fmt::format("the production at line {}: {}", c.rule->line, error.what()));
    }
  }

  // Erases from every '%' to the end of its branch (the ']' stays), then fixes checkpoints.
  void cut(ModuleString<Sym>& s) const {
    const Sym cut_sym = static_cast<Sym>(p_.cut);
    Sym* S = s.symbols.data();
    double* P = s.params.data();
    const std::size_t n = s.size();
    std::size_t w = 0, pw = 0, pr = 0;
    for (std::size_t r = 0; r < n;) {
      if (S[r] == cut_sym) {
        int depth = 0;
        for (; r < n; ++r) {
          if (S[r] == lb_) ++depth;
          if (S[r] == rb_ && depth-- == 0) break;
          pr += arity_[S[r]];
        }
        continue;
      }
      std::uint32_t a = arity_[S[r]];
      S[w++] = S[r];
      if (a) std::memmove(P + pw, P + pr, a * sizeof(double));
      pw += a;
      pr += a;
      ++r;
    }
    s.symbols.truncate(w);
    s.params.truncate(pw);
    if (parametric_) checkpoint(s, 0, w, 0);
  }

  const ir::Program& p_;
  const ir::RuleSet& set_;
  std::vector<Compiled> rules_;
  std::vector<std::uint32_t> arity_;
  std::vector<char> skipped_;
  std::vector<Kind> kind_;
  std::vector<std::vector<Weighted>> draws_;
  std::vector<double> draw_total_;
  std::vector<std::uint32_t> fixed_rule_;
  std::vector<std::uint64_t> size_modules_, size_params_;
  std::size_t max_formals_ = 0;
  bool parametric_ = false, may_cut_ = false;
  Sym lb_ = 0, rb_ = 0;
};

}  // namespace lsys::derive
