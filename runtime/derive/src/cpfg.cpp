#include "cpfg.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string_view>

#include <fmt/format.h>

#include "cpfg_files.hpp"
#include "cpfg_lsystems.hpp"
#include "cpfg_modules.hpp"
#include "cpfg_random.hpp"
#include "eval.hpp"
#include "lsys/core/limits.hpp"

namespace lsys::derive {

namespace {

using Modules = CpfgModules;

class Scan {
 public:
  Scan(const ir::Program& p, const Options& o)
      : p_(p),
        o_(o),
        select_{o.seed == 0 ? 0 : (std::uint64_t{155} << 32) + (o.seed & 0xFFFF)},
        // A module of the scan's strings takes a symbol, a parameter offset and (about) a
        // parameter: 24 bytes, in two strings at once.
        max_modules_(std::min(o.max_modules ? o.max_modules : default_max_modules(),
                              core::items_in_memory(2, 2 * 24))),
        files_(p.source_folder.empty() ? "." : p.source_folder, o.output_folder),
        lsystems_(p) {
    std::uint32_t most = 0;
    for (const ir::RuleSet* set : {&p.productions, &p.decomposition, &p.interpretation})
      for (const ir::Rule& r : set->rules) most = std::max(most, r.formal_count);
    formals_.resize(most);
    skip_branch_ = p.find("=", 0);
    for (const ir::CpfgFunction& f : p.functions) random_.functions.emplace_back(f);
    for (const ir::CpfgCurve& c : p.curves) random_.curves.emplace_back(c);
    random_.files = &files_;
    vars_.assign(p.variables.size(), 0);
    if (p.length_variable != ir::kNoExpr) vars_[p.length_variable] = p.derivation_length;
    run(p.arrays, "Define:");
    run(p.start, "Start:");
    random_.stopped = false;  // cpfg's stop() in Start: stops nothing
  }

  // Whether stop() was called where it ends the derivation (cpfg's window).
  bool stopped() const { return p_.cpfg_window && random_.stopped; }

  void commit() { files_.commit(); }  // writes the files the derivation wrote

  Modules axiom() {
    Modules m;
    std::size_t k = 0;
    for (ir::SymbolId s : p_.axiom) {
      const std::uint32_t n = p_.symbols[s].arity;
      std::vector<double> v(p_.axiom_params.begin() + static_cast<std::ptrdiff_t>(k),
                            p_.axiom_params.begin() + static_cast<std::ptrdiff_t>(k + n));
      for (std::uint32_t a = 0; a < n && !p_.axiom_exprs.empty(); ++a)
        v[a] = run(p_.axiom_exprs[k + a], "the axiom");
      for (double& x : v) x = single(x);
      m.push(s, v.data(), n);
      k += n;
    }
    return m;
  }

  // One derivation step of `in`.
  Modules step(const Modules& in, std::uint32_t step) {
    step_ = step;
    if (p_.step_variable != ir::kNoExpr) vars_[p_.step_variable] = step;
    run(p_.start_each, "StartEach:");
    set(in);
    Modules out;
    out_ = &out;
    lsystems_.restart();
    for (std::size_t i = 0; i < in.size();) {
      context_ = &lsystems_.settings();
      const double draw = context_->stochastic ? select_.next() : 0;
      std::size_t used = 0;
      std::size_t next = i + 1;
      if (const ir::Rule* r = choose(p_.productions, i, draw, used)) {
        block(*r, r->after);
        emit_successor(*r, p_.decomposition, 0, i, used);
        next = i + used;
      } else if (decompose_original(i, used)) {
        next = i + used;
      } else if (in.sym[i] == p_.cut && p_.symbols[in.sym[i]].arity == 0) {
        next = lsystems_.cut_end(in, i, p_.left_bracket, p_.right_bracket);
      } else {
        out.push(in.sym[i], in.params(i), p_.symbols[in.sym[i]].arity);
      }
      for (; i < next; ++i) lsystems_.follow(in.sym[i], in.params(i), i, step);
      check_size();
    }
    run(p_.end_each, "EndEach:");
    if (step == o_.steps && step >= p_.derivation_length) run(p_.end, "End:");
    return out;
  }

  // The homomorphism of `in`; marks as interpret()'s.
  // Contexts are read with the first L-system's ignore: list; each module is rewritten by the
  // L-system that the '?(n)' and '$' written before it make current. Without a homomorphism
  // of the first L-system cpfg applies none.
  Modules interpret(const Modules& in, std::vector<std::uint64_t>* marks) {
    step_ = o_.steps + 1;
    set(in);
    Modules out;
    out_ = &out;
    std::size_t next_mark = 0;
    lsystems_.restart();
    context_ = &lsystems_.first();
    own_.clear();
    for (std::uint32_t l = 0; l < lsystems_.count(); ++l) {
      const std::optional<std::uint64_t> seed = lsystems_.at(l).homomorphism_seed;
      own_.push_back(seed ? std::optional<Rand48>(Rand48::seeded(*seed)) : std::nullopt);
    }
    for (std::size_t i = 0; i < in.size();) {
      const std::uint64_t start = out.size();
      std::size_t used = 1;
      if (const ir::Rule* r =
              lsystems_.homomorphism() ? first(p_.interpretation, i, used) : nullptr;
          r != nullptr && lsystems_.settings().depth_interpretation > 0) {
        // A homomorphism with a seed of its own draws from its own sequence once chosen.
        Rand48* own = own_[lsystems_.current()] ? &*own_[lsystems_.current()] : nullptr;
        if (own) std::swap(random_.r, *own);
        block(*r, r->after);
        emit_successor(*r, p_.interpretation, 1, i, used);
        if (own) std::swap(random_.r, *own);
      } else {
        used = 1;
        out.push(in.sym[i], in.params(i), p_.symbols[in.sym[i]].arity);
      }
      if (marks)
        while (next_mark < marks->size() && (*marks)[next_mark] < i + used)
          (*marks)[next_mark++] = start;
      if (lsystems_.homomorphism())
        for (std::uint64_t k = start; k < out.size(); ++k)
          lsystems_.follow(out.sym[k], out.params(k), k, step_);
      i += used;
    }
    return out;
  }

 private:
  void set(const Modules& in) {
    in_ = &in;
    match_ = matching_brackets(in, p_.left_bracket, p_.right_bracket);
  }

  void bind(std::uint32_t slot, std::size_t i) {
    const std::uint32_t n = p_.symbols[in_->sym[i]].arity;
    std::copy(in_->params(i), in_->params(i) + n, formals_.begin() + slot);
  }

  // The strict predecessor of `r` at i (its modules in a row, nothing skipped); the number of
  // modules it covers, or 0.
  std::size_t strict(const ir::Rule& r, std::size_t i, std::uint32_t slot) {
    const std::size_t n = 1 + r.predecessor_rest.size();
    if (i + n > in_->size() || in_->sym[i] != r.predecessor) return 0;
    for (std::size_t k = 1; k < n; ++k)
      if (in_->sym[i + k] != r.predecessor_rest[k - 1]) return 0;
    for (std::size_t k = 0; k < n; ++k) {
      bind(slot, i + k);
      slot += p_.symbols[in_->sym[i + k]].arity;
    }
    return n;
  }

  bool right(const ir::Rule& r, std::size_t j, std::uint32_t slot) {
    bool wrapped = false;
    for (ir::SymbolId want : r.right) {
      // cpfg's '=' in a right context: on to the end of the current branch.
      if (want == skip_branch_) {
        j = branch_end(*in_, j == 0 ? 0 : j - 1, p_.left_bracket, p_.right_bracket);
        continue;
      }
      for (;;) {
        // A ring L-system's string goes on at its start (once round at most).
        if (j >= in_->size() && context_->ring && !wrapped) {
          j = 0;
          wrapped = true;
        }
        if (j >= in_->size()) return false;
        const ir::SymbolId s = in_->sym[j];
        if ((*context_->skipped)[s]) {
          ++j;
        } else if (s == p_.left_bracket && want != p_.left_bracket) {
          if (match_[j] == kNoMatch) return false;
          j = match_[j] + 1;
        } else {
          break;
        }
      }
      if (in_->sym[j] != want) return false;
      bind(slot, j);
      slot += p_.symbols[want].arity;
      ++j;
    }
    return true;
  }

  bool left(const ir::Rule& r, std::size_t i) {
    std::uint32_t slot = 0;
    std::vector<std::uint32_t>& slots = left_slots_;
    slots.clear();
    for (ir::SymbolId s : r.left) {
      slots.push_back(slot);
      slot += p_.symbols[s].arity;
    }
    std::size_t j = i;
    bool wrapped = false;
    for (std::size_t k = r.left.size(); k-- > 0;) {
      for (;;) {
        if (j == 0 && context_->ring && !wrapped) {
          j = in_->size();
          wrapped = true;
        }
        if (j == 0) return false;
        const ir::SymbolId s = in_->sym[j - 1];
        if (s == p_.right_bracket && match_[j - 1] != kNoMatch) {
          j = match_[j - 1];
        } else if (s == p_.left_bracket || (*context_->skipped)[s]) {
          --j;
        } else {
          break;
        }
      }
      if (in_->sym[j - 1] != r.left[k]) return false;
      bind(slots[k], j - 1);
      --j;
    }
    return true;
  }

  static std::uint32_t arity_sum(const ir::Program& p, const std::vector<ir::SymbolId>& s) {
    std::uint32_t n = 0;
    for (ir::SymbolId x : s) n += p.symbols[x].arity;
    return n;
  }

  // A block of the file (not of a production); `what` names it in messages.
  double run(std::uint32_t e, std::string_view what) {
    if (e == ir::kNoExpr) return 0;
    try {
      return evaluate<true>(p_, p_.exprs[e], formals_.data(), &random_, vars_.data());
    } catch (const DerivationError& error) {
      throw DerivationError(fmt::format("derivation step {}: {} {}", step_, what, error.what()));
    }
  }

  void block(const ir::Rule& r, std::uint32_t e) {
    if (e != ir::kNoExpr) eval(r, e);
  }

  double eval(const ir::Rule& r, std::uint32_t e) {
    try {
      return evaluate<true>(p_, p_.exprs[e], formals_.data(), &random_, vars_.data());
    } catch (const DerivationError& error) {
      throw DerivationError(fmt::format("derivation step {}: the production at line {}: {}", step_,
                                        r.line, error.what()));
    }
  }

  // Whether `r` applies at i of the old string (its predecessor, contexts, pre-condition block
  // and condition), with the modules it covers in `used`; its formals are bound then.
  bool applies(const ir::Rule& r, std::size_t i, std::size_t& used) {
    const std::uint32_t pred_slot = arity_sum(p_, r.left);
    used = strict(r, i, pred_slot);
    if (used == 0) return false;
    const std::uint32_t right_slot =
        pred_slot + p_.symbols[r.predecessor].arity + arity_sum(p_, r.predecessor_rest);
    if (!right(r, i + used, right_slot) || !left(r, i)) return false;
    block(r, r.before);
    return r.condition == ir::kNoExpr || eval(r, r.condition) != 0;
  }

  const ir::Rule* first(const ir::RuleSet& set, std::size_t i, std::size_t& used) {
    if (set.rules.empty()) return nullptr;
    for (std::uint32_t k : set.by_symbol[in_->sym[i]])
      if (set.rules[k].lsystem == lsystems_.current() && applies(set.rules[k], i, used))
        return &set.rules[k];
    return nullptr;
  }

  // The production for position i: the first that applies, or one drawn among all that do.
  const ir::Rule* choose(const ir::RuleSet& set, std::size_t i, double draw, std::size_t& used) {
    if (!context_->stochastic) return first(set, i, used);
    candidates_.clear();
    float total = 0;
    for (std::uint32_t k : set.by_symbol[in_->sym[i]]) {
      const ir::Rule& r = set.rules[k];
      std::size_t n = 0;
      if (r.lsystem != lsystems_.current() || !applies(r, i, n)) continue;
      const float prob =
          r.probability == ir::kNoExpr ? 1.0f : static_cast<float>(eval(r, r.probability));
      total += prob;
      candidates_.push_back({&r, prob, n, std::vector<double>(formals_)});
    }
    auto left = static_cast<float>(static_cast<double>(total) * draw);
    for (const Candidate& c : candidates_) {
      left -= c.probability;
      if (left <= 0) {
        formals_ = c.formals;
        used = c.used;
        return c.rule;
      }
    }
    return nullptr;
  }

  // Writes the successor of `r` (its formals bound) with `set` applied to each module from
  // `depth`; the rewritten modules lie at [i, i + used) of the old string.
  void emit_successor(const ir::Rule& r, const ir::RuleSet& set, std::uint32_t depth, std::size_t i,
                      std::size_t used) {
    rewrite(set, successor(r), depth, i, used);
  }

  // The successor of `r` (its formals bound), its parameters evaluated.
  Modules successor(const ir::Rule& r) {
    Modules modules;
    std::vector<double> params;
    for (const ir::SuccessorModule& m : r.successor) {
      params.clear();
      for (std::uint32_t e : m.args) {
        const double v = single(eval(r, e));
        if (!std::isfinite(v))
          throw DerivationError(fmt::format(
              "derivation step {}: the production at line {} gives module {} at position {} of "
              "the string a parameter that is not finite ({})",
              step_, r.line, p_.symbols[m.symbol].name, out_->size() + modules.size(), v));
        params.push_back(v);
      }
      modules.push(m.symbol, params.data(), static_cast<std::uint32_t>(params.size()));
    }
    return modules;
  }

  // Modules written at `depth` of `set`'s rewriting: each run of them that the strict
  // predecessor of a rule of `set` matches (contexts in the old string around [i, i + used))
  // rewritten again while the depth stays under the set's maximum, the others written as they
  // are. The runs being rewritten are kept on a stack of their own, innermost last, so that a
  // decomposition as deep as cpfg allows (a 'maximum depth:' of thousands) does not outgrow
  // the call stack.
  void rewrite(const ir::RuleSet& set, Modules seq, std::uint32_t depth, std::size_t i,
               std::size_t used) {
    struct Level {
      Modules seq;
      std::size_t next;  // the module to rewrite next
      std::uint32_t depth;
    };
    std::vector<Level> levels;
    levels.push_back({std::move(seq), 0, depth});
    while (!levels.empty()) {
      Level& level = levels.back();
      const Modules& s = level.seq;
      const std::size_t k = level.next;
      if (k >= s.size()) {
        levels.pop_back();
        continue;
      }
      const ir::Rule* chosen = nullptr;
      std::size_t n = 1;
      if (!set.rules.empty() && level.depth < depth_limit(set))
        for (std::uint32_t index : set.by_symbol[s.sym[k]]) {
          const ir::Rule& r = set.rules[index];
          if (r.lsystem != lsystems_.current()) continue;
          n = 1 + r.predecessor_rest.size();
          if (k + n > s.size() || !std::equal(r.predecessor_rest.begin(), r.predecessor_rest.end(),
                                              s.sym.begin() + static_cast<std::ptrdiff_t>(k + 1)))
            continue;
          std::uint32_t slot = arity_sum(p_, r.left);
          for (std::size_t m = k; m < k + n; ++m) {
            std::copy(s.params(m), s.params(m + 1), formals_.begin() + slot);
            slot += p_.symbols[s.sym[m]].arity;
          }
          if (!right(r, i + used, slot) || !left(r, i)) continue;
          block(r, r.before);
          if (r.condition != ir::kNoExpr && eval(r, r.condition) == 0) continue;
          chosen = &r;
          break;
        }
      if (chosen == nullptr) {
        out_->push(s.sym[k], s.params(k), p_.symbols[s.sym[k]].arity);
        check_size();
        ++level.next;
        continue;
      }
      level.next += n;
      const std::uint32_t inner = level.depth + 1;
      if (levels.size() >= kMaxNesting)
        throw DerivationError(
            fmt::format("derivation step {}: the decomposition or homomorphism nests deeper than "
                        "{} levels (lower its 'maximum depth:')",
                        step_, kMaxNesting));
      block(*chosen, chosen->after);
      Modules written = successor(*chosen);
      levels.push_back({std::move(written), 0, inner});  // `level` is not used past here
    }
  }

  // Decomposition of a module no production rewrote; false when none applies to it.
  bool decompose_original(std::size_t i, std::size_t& used) {
    if (p_.decomposition.rules.empty() || depth_limit(p_.decomposition) == 0) return false;
    const ir::Rule* r = first(p_.decomposition, i, used);
    if (r == nullptr) return false;
    block(*r, r->after);
    emit_successor(*r, p_.decomposition, 1, i, used);
    return true;
  }

  // The maximum depth of `set` (the decomposition or the homomorphism) in the current L-system.
  std::uint32_t depth_limit(const ir::RuleSet& set) const {
    const CpfgLsystem& l = lsystems_.settings();
    return &set == &p_.interpretation ? l.depth_interpretation : l.depth_decomposition;
  }

  void check_size() const {
    if (out_->size() > max_modules_)
      throw DerivationError(fmt::format(
          "derivation step {} would make more than {} modules, over the limit (raise it with "
          "--max-modules)",
          step_, max_modules_));
  }

  // Deeper than this, a decomposition or homomorphism is taken to run away (cpfg's own
  // examples go a few thousand levels deep).
  static constexpr std::size_t kMaxNesting = 100000;

  struct Candidate {
    const ir::Rule* rule;
    float probability;
    std::size_t used;
    std::vector<double> formals;
  };

  const ir::Program& p_;
  const Options& o_;
  Rand48 select_;
  CpfgRandom random_;
  std::uint64_t max_modules_;
  CpfgFiles files_;
  std::uint32_t step_ = 0;
  const Modules* in_ = nullptr;
  Modules* out_ = nullptr;
  std::vector<std::size_t> match_;
  std::vector<double> formals_;
  std::vector<double> vars_;
  ir::SymbolId skip_branch_ = ir::kNoSymbol;
  std::vector<std::uint32_t> left_slots_;
  std::vector<Candidate> candidates_;
  CpfgLsystems lsystems_;
  std::vector<std::optional<Rand48>> own_;  // each L-system's homomorphism's own sequence
  const CpfgLsystem* context_ = nullptr;    // whose ignore: list and ring contexts follow
};

}  // namespace

Result derive_cpfg(const ir::Program& p, const Options& o) {
  const auto start = std::chrono::steady_clock::now();
  Scan scan(p, o);
  Modules s = scan.axiom();
  Result r;
  const auto answer = [&](std::uint32_t steps_made) {
    if (!o.environment) return;
    String shared = string_of(p, s);
    o.environment(shared, steps_made);
    s = modules_of(p, shared);
  };
  answer(0);
  std::uint32_t made = 0;
  while (made < o.steps && !scan.stopped()) {
    s = scan.step(s, ++made);
    answer(made);
    r.stats.peak_bytes = std::max<std::uint64_t>(
        r.stats.peak_bytes, s.sym.capacity() * sizeof(ir::SymbolId) +
                                s.par.capacity() * sizeof(double) + s.at.capacity() * 8);
    if (o.progress) o.progress(made, s.size());
  }
  r.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.stats.modules = s.size();
  r.stats.steps = made;
  r.string = string_of(p, s);
  scan.commit();
  return r;
}

String interpret_cpfg(const ir::Program& p, const String& string, const Options& o,
                      std::vector<std::uint64_t>* marks) {
  Scan scan(p, o);  // never committed: the files are the derivation's, not the homomorphism's
  return string_of(p, scan.interpret(modules_of(p, string), marks));
}

}  // namespace lsys::derive
