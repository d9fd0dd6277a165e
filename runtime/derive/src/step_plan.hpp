// The plan of one rewriting step: the chunks it cuts the string into (on checkpoints, a few
// per thread), what the size pass counts in each, where each chunk writes its output, and
// the limits the output must stay under.
#pragma once

#include <algorithm>
#include <vector>

#include <fmt/format.h>

#include "lsys/core/parallel.hpp"
#include "lsys/derive/derive.hpp"

namespace lsys::derive {

struct StepLimits {
  std::uint64_t max_modules;
  std::uint64_t max_bytes;  // of the two live strings
  unsigned threads;
};

// What the size pass finds in a chunk: the modules and parameters it will write, and how
// many of its modules a rule rewrites.
struct Counts {
  std::uint64_t modules = 0, params = 0, applied = 0;
};

// Modules [begin(c), begin(c + 1)) of the n make chunk c.
struct Chunks {
  std::size_t n = 0;
  std::size_t per = kCheckpoint;
  std::size_t count = 1;
  std::size_t begin(std::size_t c) const { return std::min(n, c * per); }
};

// Chunks start on checkpoints; aim for a few per thread.
inline Chunks chunks_of(std::size_t n, unsigned threads) {
  Chunks out;
  out.n = n;
  if (threads > 1) {
    std::size_t want = n / (threads * 4) + 1;
    out.per = std::max<std::size_t>(kCheckpoint * 4,
                                    (want + kCheckpoint - 1) / kCheckpoint * kCheckpoint);
  } else {
    out.per = std::max<std::size_t>(n, 1);
  }
  out.count = std::max<std::size_t>(1, (n + out.per - 1) / out.per);
  return out;
}

// The param offset of the first module of chunk c.
template <typename Sym>
std::uint64_t first_param(const ModuleString<Sym>& in, const Chunks& chunks, std::size_t c,
                          bool parametric) {
  std::size_t m = chunks.begin(c);
  if (!parametric || m >= chunks.n) return m >= chunks.n ? in.params.size() : 0;
  return in.checkpoints[m / kCheckpoint];
}

// Where each chunk's output starts (a last entry for the end), and the rewritten modules.
struct Offsets {
  std::vector<std::uint64_t> modules, params;
  std::uint64_t applied = 0;
};

inline Offsets offsets_of(const std::vector<Counts>& counts) {
  Offsets o;
  o.modules.assign(counts.size() + 1, 0);
  o.params.assign(counts.size() + 1, 0);
  for (std::size_t c = 0; c < counts.size(); ++c) {
    o.modules[c + 1] = o.modules[c] + counts[c].modules;
    o.params[c + 1] = o.params[c] + counts[c].params;
    o.applied += counts[c].applied;
  }
  return o;
}

inline void check_modules(std::uint32_t step, std::uint64_t total, const StepLimits& limits) {
  if (total > limits.max_modules)
    throw DerivationError(
        fmt::format("derivation step {} would make {} modules, over the limit of {} (raise it with "
                    "--max-modules)",
                    step, total, limits.max_modules));
}

// `need`: the bytes of the input and the output strings together.
inline void check_bytes(std::uint32_t step, std::uint64_t need, std::uint64_t total,
                        const StepLimits& limits) {
  if (need > limits.max_bytes)
    throw DerivationError(fmt::format(
        "derivation step {} would need {} MiB for its strings ({} modules), over the memory "
        "limit of {} MiB",
        step, need >> 20, total, limits.max_bytes >> 20));
}

// Runs f(c) for every chunk on the threads; a DerivationError names the step.
template <typename F>
void for_each_chunk(const StepLimits& limits, const Chunks& chunks, std::uint32_t step, F&& f) {
  try {
    core::parallel_for(limits.threads, chunks.count, f);
  } catch (const DerivationError& e) {
    throw DerivationError(fmt::format("derivation step {}: {}", step, e.what()));
  }
}

}  // namespace lsys::derive
