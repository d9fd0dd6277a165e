// The alphabet as the rewriter sees it (arities, brackets, the symbols context matching
// skips), and the edits of a module string that need nothing else: copies, checkpoints and
// cuts.
#pragma once

#include <cstring>
#include <type_traits>
#include <vector>

#include "lsys/derive/derive.hpp"

namespace lsys::derive {

template <typename Sym>
struct Alphabet {
  std::vector<std::uint32_t> arity;
  std::vector<char> skipped;  // by context matching
  Sym lb = 0, rb = 0;
};

// memcpy of n elements; an empty successor or parameter list may have no buffer at all. Up
// to 64 bytes, the size of most successors and their parameters, as two fixed-size copies
// that overlap in the middle, inline rather than a call.
template <typename T>
inline void copy(T* to, const T* from, std::size_t n) {
  const std::size_t bytes = n * sizeof(T);
  auto* d = reinterpret_cast<unsigned char*>(to);
  const auto* s = reinterpret_cast<const unsigned char*>(from);
  auto both_ends = [&](auto size) {
    std::memcpy(d, s, size);
    std::memcpy(d + bytes - size, s + bytes - size, size);
  };
  if (bytes > 64) {
    std::memcpy(d, s, bytes);
  } else if (bytes > 32) {
    both_ends(std::integral_constant<std::size_t, 32>{});
  } else if (bytes > 16) {
    both_ends(std::integral_constant<std::size_t, 16>{});
  } else if (bytes >= 8) {
    both_ends(std::integral_constant<std::size_t, 8>{});
  } else if (bytes >= 4) {
    both_ends(std::integral_constant<std::size_t, 4>{});
  } else {
    for (std::size_t i = 0; i < bytes; ++i) d[i] = s[i];
  }
}

// The param offsets of checkpoints of modules [from, to), whose first has param `param`.
template <typename Sym>
void fill_checkpoints(ModuleString<Sym>& s, const std::vector<std::uint32_t>& arity,
                      std::uint64_t from, std::uint64_t to, std::uint64_t param) {
  std::uint64_t k = (from + kCheckpoint - 1) / kCheckpoint;
  std::uint64_t m = from;
  const Sym* sym = s.symbols.data();
  for (; k * kCheckpoint < to; ++k) {
    for (; m < k * kCheckpoint; ++m) param += arity[sym[m]];
    s.checkpoints[k] = param;
  }
}

// Erases from every `cut` to the end of its branch (the ']' stays), then fixes checkpoints.
// Each entry of `marks`, when given, a module index (ascending), becomes the number of
// modules kept before it.
template <typename Sym>
void cut_branches(ModuleString<Sym>& s, const Alphabet<Sym>& alpha, Sym cut, bool parametric,
                  std::vector<std::uint64_t>* marks) {
  Sym* S = s.symbols.data();
  double* P = s.params.data();
  const std::size_t n = s.size();
  std::uint64_t* mark = marks ? marks->data() : nullptr;
  std::uint64_t* const mark_end = marks ? mark + marks->size() : nullptr;
  std::size_t w = 0, pw = 0, pr = 0;
  for (std::size_t r = 0; r < n;) {
    for (; mark != mark_end && *mark <= r; ++mark) *mark = w;
    if (S[r] == cut) {
      int depth = 0;
      for (; r < n; ++r) {
        if (S[r] == alpha.lb) ++depth;
        if (S[r] == alpha.rb && depth-- == 0) break;
        pr += alpha.arity[S[r]];
      }
      continue;
    }
    std::uint32_t a = alpha.arity[S[r]];
    S[w++] = S[r];
    if (a) std::memmove(P + pw, P + pr, a * sizeof(double));
    pw += a;
    pr += a;
    ++r;
  }
  for (; mark != mark_end; ++mark) *mark = w;
  s.symbols.truncate(w);
  s.params.truncate(pw);
  if (parametric) fill_checkpoints(s, alpha.arity, 0, w, 0);
}

}  // namespace lsys::derive
