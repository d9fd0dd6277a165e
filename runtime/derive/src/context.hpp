// Whether a production applies to a module: its left and right contexts, matched as cpfg
// does (see LANGUAGE.md for the bracket rules), then its condition. Matching binds the
// formals of the context modules and the predecessor.
#pragma once

#include <algorithm>

#include "alphabet.hpp"
#include "rule.hpp"

namespace lsys::derive {

// Left context: see LANGUAGE.md. `pj` is the param offset just past module j.
template <typename Sym>
bool match_left(const Alphabet<Sym>& alpha, const CompiledRule<Sym>& c, const Sym* S,
                const double* P, std::size_t i, std::uint64_t po, double* formals) {
  std::ptrdiff_t j = static_cast<std::ptrdiff_t>(i) - 1;
  std::uint64_t pj = po;
  for (std::ptrdiff_t k = static_cast<std::ptrdiff_t>(c.left.size()) - 1; k >= 0;) {
    if (j < 0) return false;
    Sym s = S[j];
    if (s == alpha.rb) {
      int depth = 0;
      for (;; --j) {
        if (j < 0) return false;
        Sym t = S[j];
        pj -= alpha.arity[t];
        if (t == alpha.rb) ++depth;
        if (t == alpha.lb && --depth == 0) break;
      }
      --j;
      continue;
    }
    if (s == alpha.lb || alpha.skipped[s]) {
      pj -= alpha.arity[s];
      --j;
      continue;
    }
    if (s != c.left[k]) return false;
    std::uint32_t a = alpha.arity[s];
    pj -= a;
    std::copy(P + pj, P + pj + a, formals + c.left_slot[k]);
    --j;
    --k;
  }
  return true;
}

// Skips a branch starting at S[j] == '['; returns the index past its ']' (or n).
template <typename Sym>
std::size_t skip_branch(const Alphabet<Sym>& alpha, const Sym* S, std::size_t n, std::size_t j,
                        std::uint64_t& pj) {
  int depth = 0;
  for (; j < n; ++j) {
    Sym t = S[j];
    pj += alpha.arity[t];
    if (t == alpha.lb) ++depth;
    if (t == alpha.rb && --depth == 0) return j + 1;
  }
  return n;
}

template <typename Sym>
bool match_right(const Alphabet<Sym>& alpha, const CompiledRule<Sym>& c, const Sym* S,
                 const double* P, std::size_t n, std::size_t i, std::uint64_t po, double* formals) {
  std::size_t j = i + 1;
  std::uint64_t pj = po + alpha.arity[S[i]];
  for (std::size_t k = 0; k < c.right.size(); ++k) {
    Sym r = c.right[k];
    if (r == alpha.lb) {
      while (j < n && alpha.skipped[S[j]]) pj += alpha.arity[S[j++]];
      if (j >= n || S[j] != alpha.lb) return false;
      ++j;
      continue;
    }
    if (r == alpha.rb) {
      int depth = 0;
      for (;; ++j) {
        if (j >= n) return false;
        Sym t = S[j];
        if (t == alpha.rb && depth-- == 0) break;
        if (t == alpha.lb) ++depth;
        pj += alpha.arity[t];
      }
      ++j;
      continue;
    }
    for (;;) {
      if (j >= n) return false;
      Sym t = S[j];
      if (t == alpha.lb) {
        j = skip_branch(alpha, S, n, j, pj);
        continue;
      }
      if (t == alpha.rb) return false;
      if (alpha.skipped[t]) {
        pj += alpha.arity[t];
        ++j;
        continue;
      }
      break;
    }
    if (S[j] != r) return false;
    std::uint32_t a = alpha.arity[r];
    std::copy(P + pj, P + pj + a, formals + c.right_slot[k]);
    pj += a;
    ++j;
  }
  return true;
}

// Whether rule c applies to module i of the string (S, P) of n modules, whose parameters
// start at po; fills `formals`.
template <typename Sym>
bool applies(const ir::Program& p, const Alphabet<Sym>& alpha, const CompiledRule<Sym>& c,
             const Sym* S, const double* P, std::size_t n, std::size_t i, std::uint64_t po,
             double* formals, core::Random& rng) {
  if (!c.left.empty() && !match_left(alpha, c, S, P, i, po, formals)) return false;
  if (!c.right.empty() && !match_right(alpha, c, S, P, n, i, po, formals)) return false;
  std::copy(P + po, P + po + alpha.arity[S[i]], formals + c.pred_slot);
  if (c.rule->condition != ir::kNoExpr &&
      eval_rule(p, *c.rule, c.rule->condition, formals, &rng) == 0)
    return false;
  return true;
}

}  // namespace lsys::derive
