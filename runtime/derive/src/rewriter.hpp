// One parallel rewriting step of a rule set over a module string (productions,
// decomposition or interpretation rules alike): a size pass, then a write pass, over the
// chunks of the step's plan.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstring>
#include <vector>

#include "alphabet.hpp"
#include "context.hpp"
#include "lsys/core/random.hpp"
#include "lsys/derive/derive.hpp"
#include "rule.hpp"
#include "step_plan.hpp"

namespace lsys::derive {

template <typename Sym>
class Rewriter {
 public:
  Rewriter(const ir::Program& p, const ir::RuleSet& set) : p_(p), set_(set) {
    const std::size_t n = p.symbols.size();
    alpha_.arity.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      alpha_.arity[s] = p.symbols[s].arity;
      parametric_ = parametric_ || alpha_.arity[s] > 0;
    }
    alpha_.skipped.assign(p.skipped_in_context.begin(), p.skipped_in_context.end());
    alpha_.lb = static_cast<Sym>(p.left_bracket);
    alpha_.rb = static_cast<Sym>(p.right_bracket);
    for (const ir::Rule& r : set.rules) rules_.push_back(compile_rule<Sym>(p_, alpha_.arity, r));
    kind_.assign(n, Kind::Identity);
    draws_.assign(n, {});
    draw_total_.assign(n, 0);
    fixed_rule_.assign(n, 0);
    size_modules_.assign(n, 1);
    size_params_.assign(alpha_.arity.begin(), alpha_.arity.end());
    for (std::size_t s = 0; s < n; ++s) classify(s, set.by_symbol[s]);
    lay_out_blocks();
    for (const Compiled& c : rules_)
      if (std::find(c.symbols.begin(), c.symbols.end(), static_cast<Sym>(p.cut)) != c.symbols.end())
        may_cut_ = true;
    for (const ir::Expr& x : p.exprs)
      if (x.stack > kMaxStack)
        throw DerivationError("an expression is too deeply nested to evaluate");
  }

  bool has_rules() const { return !set_.rules.empty(); }

  // Rewrites `in` once. `applied` receives the number of modules that a rule rewrote. Each
  // entry of `marks`, when given, an index into `in` (ascending), becomes the index of the
  // output where that module's successor starts.
  ModuleString<Sym> step(const ModuleString<Sym>& in, std::uint32_t step, std::uint64_t seed,
                         const StepLimits& limits, std::uint64_t& applied,
                         std::uint64_t& peak_bytes,
                         std::vector<std::uint64_t>* marks = nullptr) const {
    const Chunks chunks = chunks_of(in.size(), limits.threads);
    std::vector<Counts> counts(chunks.count);
    for_each_chunk(limits, chunks, step, [&](std::size_t c) {
      counts[c] = size_chunk(in, chunks.begin(c), chunks.begin(c + 1),
                             first_param(in, chunks, c, parametric_), step, seed);
    });
    const Offsets o = offsets_of(counts);
    applied = o.applied;
    const std::uint64_t total = o.modules[chunks.count];
    check_modules(step, total, limits);
    const std::uint64_t need = in.bytes() + total * sizeof(Sym) +
                               o.params[chunks.count] * sizeof(double) +
                               (parametric_ ? (total / kCheckpoint + 1) * 8 : 0);
    check_bytes(step, need, total, limits);
    ModuleString<Sym> out;
    out.symbols = Buffer<Sym>(total);
    out.params = Buffer<double>(o.params[chunks.count]);
    if (parametric_) out.checkpoints = Buffer<std::uint64_t>(total / kCheckpoint + 1);
    peak_bytes = std::max<std::uint64_t>(peak_bytes, in.bytes() + out.bytes());
    for_each_chunk(limits, chunks, step, [&](std::size_t c) {
      write_chunk(in, chunks.begin(c), chunks.begin(c + 1), first_param(in, chunks, c, parametric_),
                  step, seed, out.symbols.data(), out.symbols.data() + o.modules[c],
                  out.symbols.data() + o.modules[c + 1], out.params.data() + o.params[c]);
      if (parametric_)
        fill_checkpoints(out, alpha_.arity, o.modules[c], o.modules[c + 1], o.params[c]);
    });
    // The size pass again, on one thread, counting the output before each mark: the marks
    // are few and wanted rarely (the query modules of a grammar with interpretation rules),
    // so the passes above keep no per-module sizes for them.
    if (marks)
      size_chunk<true>(in, 0, in.size(), 0, step, seed, marks->data(),
                       marks->data() + marks->size());
    if (may_cut_) cut_branches(out, alpha_, static_cast<Sym>(p_.cut), parametric_, marks);
    return out;
  }

 private:
  using Compiled = CompiledRule<Sym>;

  // Identity: no rule. Fixed: one context-free, unconditional, certain rule. Draw: only
  // context-free, unconditional rules with constant probabilities. General: the rest.
  enum class Kind : std::uint8_t { Identity, Fixed, Draw, General };

  struct Weighted {
    double weight;
    std::uint32_t rule;
  };

  // The kind of symbol s, whose rules are `list`, and what the passes keep for that kind.
  void classify(std::size_t s, const std::vector<std::uint32_t>& list) {
    if (list.empty()) return;
    const ir::Rule& r = set_.rules[list.front()];
    bool simple = list.size() == 1 && r.left.empty() && r.right.empty() &&
                  r.condition == ir::kNoExpr && r.probability == ir::kNoExpr;
    kind_[s] = simple ? Kind::Fixed : Kind::General;
    if (!simple && drawable(list)) {
      kind_[s] = Kind::Draw;
      for (std::uint32_t k : list) {
        double w = *constant_of(p_, set_.rules[k].probability);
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
      max_formals_ = std::max<std::size_t>(max_formals_, set_.rules[k].formal_count);
  }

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

  bool applies(const Compiled& c, const Sym* S, const double* P, std::size_t n, std::size_t i,
               std::uint64_t po, double* formals, core::Random& rng) const {
    return derive::applies(p_, alpha_, c, S, P, n, i, po, formals, rng);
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
        double w = d.constant_probability
                       ? *d.constant_probability
                       : eval_rule(p_, *d.rule, d.rule->probability, formals, &rng);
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

  // The size pass over modules [begin, end), whose first has param `po`. With kMarks, each
  // of [mark, mark_end) (ascending module indices) becomes the count of modules written
  // before that module.
  template <bool kMarks = false>
  Counts size_chunk(const ModuleString<Sym>& in, std::size_t begin, std::size_t end,
                    std::uint64_t po, std::uint32_t step, std::uint64_t seed,
                    std::uint64_t* mark = nullptr, std::uint64_t* mark_end = nullptr) const {
    Counts out;
    const Sym* S = in.symbols.data();
    std::vector<double> formals(max_formals_ + 1);
    for (std::size_t i = begin; i < end; ++i) {
      if constexpr (kMarks)
        for (; mark != mark_end && *mark <= i; ++mark) *mark = out.modules;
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
          out.params += alpha_.arity[s];
        } else {
          out.modules += rules_[r].symbols.size();
          out.params += rules_[r].params.size();
          ++out.applied;
        }
      }
      po += alpha_.arity[s];
    }
    if constexpr (kMarks)
      for (; mark != mark_end; ++mark) *mark = out.modules;
    return out;
  }

  // Writes a successor at os (module os - base of the output) and its parameters at opar.
  // Throws DerivationError when a parameter it computes is not finite.
  void emit(const Compiled& c, const double* formals, core::Random* rng, const Sym* base, Sym*& os,
            double*& opar) const {
    copy(os, c.symbols.data(), c.symbols.size());
    if (!c.params.empty()) {
      copy(opar, c.params.data(), c.params.size());
      for (const Dynamic& d : c.dynamic) {
        const double v = compute(p_, *c.rule, d, formals, rng);
        if (!std::isfinite(v)) [[unlikely]]
          not_finite(c, d, v, static_cast<std::uint64_t>(os - base));
        opar[d.slot] = v;
      }
      opar += c.params.size();
    }
    os += c.symbols.size();
  }

  [[noreturn]] void not_finite(const Compiled& c, const Dynamic& d, double v,
                               std::uint64_t at) const {
    throw DerivationError(fmt::format(
        "the production at line {} gives module {} at position {} of the string a parameter "
        "that is not finite ({})",
        c.rule->line, p_.symbols[c.symbols[d.module]].name, at + d.module, v));
  }

  // The write pass over modules [begin, end), whose first has param `po`, to os and opar.
  void write_chunk(const ModuleString<Sym>& in, std::size_t begin, std::size_t end,
                   std::uint64_t po, std::uint32_t step, std::uint64_t seed, const Sym* base,
                   Sym* os, const Sym* os_end, double* opar) const {
    const Sym* S = in.symbols.data();
    if (!blocks_.empty()) return write_blocks(S, begin, end, os, os_end);
    const double* P = in.params.data();
    std::vector<double> formals(max_formals_ + 1);
    std::size_t i = begin;
    while (i < end) {
      Sym s = S[i];
      switch (kind_[s]) {
        case Kind::Identity: {
          std::size_t j = i;
          std::uint64_t pp = po;
          while (j < end && kind_[S[j]] == Kind::Identity) pp += alpha_.arity[S[j++]];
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
            emit(c, P + po, &rng, base, os, opar);
          } else if (!c.dynamic.empty()) {
            emit(c, P + po, nullptr, base, os, opar);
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
            copy(opar, P + po, alpha_.arity[s]);
            opar += alpha_.arity[s];
          } else {
            emit(rules_[r], kind_[s] == Kind::Draw ? P + po : formals.data(), &rng, base, os, opar);
          }
          break;
        }
      }
      po += alpha_.arity[s];
      ++i;
    }
  }

  // A D0L rule set (no parameters, every symbol copied or rewritten by one fixed rule) writes
  // each module's successor as whole blocks of kBlock bytes from a table in which every
  // symbol's successor starts on a block; a block's overrun is overwritten by the next
  // successor. Other rule sets leave the table empty.
  static constexpr std::size_t kBlock = 32 / sizeof(Sym);
  void lay_out_blocks() {
    if (parametric_ || std::any_of(kind_.begin(), kind_.end(),
                                   [](Kind k) { return k != Kind::Identity && k != Kind::Fixed; }))
      return;
    const std::size_t n = kind_.size();
    block_at_.resize(n);
    padded_.resize(n);
    for (std::size_t s = 0; s < n; ++s) {
      const std::vector<Sym> one{static_cast<Sym>(s)};
      const std::vector<Sym>& to = kind_[s] == Kind::Fixed ? rules_[fixed_rule_[s]].symbols : one;
      block_at_[s] = blocks_.size();
      padded_[s] = (to.size() + kBlock - 1) / kBlock * kBlock;
      blocks_.insert(blocks_.end(), to.begin(), to.end());
      blocks_.resize(block_at_[s] + padded_[s], Sym{0});
    }
  }

  // The write pass of a D0L rule set over modules [begin, end) to os; where a successor's
  // blocks would pass os_end (another chunk's output), it is copied exactly.
  void write_blocks(const Sym* S, std::size_t begin, std::size_t end, Sym* os,
                    const Sym* os_end) const {
    for (std::size_t i = begin; i < end; ++i) {
      const Sym s = S[i];
      const Sym* from = blocks_.data() + block_at_[s];
      if (os + padded_[s] <= os_end) {
        for (std::size_t k = 0; k < padded_[s]; k += kBlock)
          std::memcpy(os + k, from + k, kBlock * sizeof(Sym));
      } else {
        copy(os, from, size_modules_[s]);
      }
      os += size_modules_[s];
    }
  }

  const ir::Program& p_;
  const ir::RuleSet& set_;
  Alphabet<Sym> alpha_;
  std::vector<Compiled> rules_;
  std::vector<Kind> kind_;
  std::vector<std::vector<Weighted>> draws_;
  std::vector<double> draw_total_;
  std::vector<std::uint32_t> fixed_rule_;
  std::vector<std::uint64_t> size_modules_, size_params_;
  std::vector<Sym> blocks_;
  std::vector<std::size_t> block_at_, padded_;
  std::size_t max_formals_ = 0;
  bool parametric_ = false, may_cut_ = false;
};

}  // namespace lsys::derive
