#include "lsys/derive/derive.hpp"

#include <chrono>
#include <thread>

#if defined(__linux__)
#include <sys/mman.h>
#endif

#include "cpfg.hpp"
#include "lsys/core/limits.hpp"
#include "rewriter.hpp"

namespace lsys::derive {

namespace {

template <typename Sym>
ModuleString<Sym> axiom_string(const ir::Program& p) {
  ModuleString<Sym> s;
  s.symbols = Buffer<Sym>(p.axiom.size());
  for (std::size_t i = 0; i < p.axiom.size(); ++i) s.symbols[i] = static_cast<Sym>(p.axiom[i]);
  s.params = Buffer<double>(p.axiom_params.size());
  std::copy(p.axiom_params.begin(), p.axiom_params.end(), s.params.data());
  s.checkpoints = Buffer<std::uint64_t>(p.axiom.size() / kCheckpoint + 1);
  std::uint64_t param = 0;
  for (std::size_t i = 0; i < p.axiom.size(); ++i) {
    if (i % kCheckpoint == 0) s.checkpoints[i / kCheckpoint] = param;
    param += p.symbols[p.axiom[i]].arity;
  }
  return s;
}

unsigned thread_count(const Options& o) {
  if (o.threads) return o.threads;
  unsigned n = std::thread::hardware_concurrency();
  return n ? n : 1;
}

StepLimits limits(const Options& o) {
  return StepLimits{o.max_modules ? o.max_modules : default_max_modules(),
                    core::physical_memory() / 4 * 3, thread_count(o)};
}

// Applies a rule set repeatedly, at most `depth` times, while some module is rewritten;
// `marks` (see Rewriter::step) follow the modules through every rewriting kept.
template <typename Sym>
ModuleString<Sym> rewrite_to_depth(const Rewriter<Sym>& rw, ModuleString<Sym> s, std::uint32_t step,
                                   std::uint32_t depth, std::uint64_t seed, const StepLimits& lim,
                                   std::uint64_t& peak,
                                   std::vector<std::uint64_t>* marks = nullptr) {
  std::vector<std::uint64_t> before;
  for (std::uint32_t d = 0; d < depth; ++d) {
    std::uint64_t applied = 0;
    if (marks) before = *marks;
    ModuleString<Sym> next =
        rw.step(s, step, seed ^ (0x5bd1e995ULL * (d + 1)), lim, applied, peak, marks);
    if (applied == 0) {
      if (marks) *marks = std::move(before);
      break;
    }
    s = std::move(next);
  }
  return s;
}

// Hands the string to the environment (Options::environment), which may change its
// parameters in place.
template <typename Sym>
void answer_environment(const Options& o, ModuleString<Sym>& s, std::uint32_t steps_made) {
  const std::size_t size = s.size();
  String shared(std::move(s));
  o.environment(shared, steps_made);
  ModuleString<Sym>* back = shared.as<Sym>();
  if (back == nullptr || back->size() != size)
    throw core::InternalError("the environment changed the modules of the string");
  s = std::move(*back);
}

template <typename Sym>
Result run(const ir::Program& p, const Options& o) {
  const StepLimits lim = limits(o);
  Rewriter<Sym> productions(p, p.productions);
  Rewriter<Sym> decomposition(p, p.decomposition);
  Result r;
  auto start = std::chrono::steady_clock::now();
  ModuleString<Sym> s = axiom_string<Sym>(p);
  r.stats.peak_bytes = s.bytes();
  if (s.size() > lim.max_modules)
    throw DerivationError(
        fmt::format("the axiom has {} modules, over the limit of {}", s.size(), lim.max_modules));
  if (o.environment) answer_environment(o, s, 0);
  for (std::uint32_t step = 1; step <= o.steps; ++step) {
    std::uint64_t applied = 0;
    s = productions.step(s, step, o.seed, lim, applied, r.stats.peak_bytes);
    if (decomposition.has_rules())
      s = rewrite_to_depth(decomposition, std::move(s), step, p.decomposition.maximum_depth, o.seed,
                           lim, r.stats.peak_bytes);
    if (o.environment) answer_environment(o, s, step);
    if (o.progress) o.progress(step, s.size());
  }
  r.stats.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  r.stats.modules = s.size();
  r.stats.steps = o.steps;
  r.string = String(std::move(s));
  return r;
}

template <typename Sym>
ModuleString<Sym> copy(const ModuleString<Sym>& s) {
  ModuleString<Sym> c;
  c.symbols = Buffer<Sym>(s.symbols.size());
  std::copy(s.symbols.data(), s.symbols.data() + s.symbols.size(), c.symbols.data());
  c.params = Buffer<double>(s.params.size());
  std::copy(s.params.data(), s.params.data() + s.params.size(), c.params.data());
  c.checkpoints = Buffer<std::uint64_t>(s.checkpoints.size());
  std::copy(s.checkpoints.data(), s.checkpoints.data() + s.checkpoints.size(),
            c.checkpoints.data());
  return c;
}

bool narrow(const ir::Program& p) {
  return p.symbols.size() <= 256;
}

String interpret_marked(const ir::Program& p, const String& string, const Options& o,
                        std::vector<std::uint64_t>* marks) {
  if (p.cpfg) return interpret_cpfg(p, string, o, marks);
  auto go = [&](const auto& s) {
    using Sym = typename std::decay_t<decltype(s)>::value_type;
    Rewriter<Sym> rw(p, p.interpretation);
    std::uint64_t peak = 0;
    return String(rewrite_to_depth(rw, copy(s), o.steps + 1, p.interpretation.maximum_depth, o.seed,
                                   limits(o), peak, marks));
  };
  if (const auto* s = string.as<std::uint8_t>()) return go(*s);
  return go(*string.as<std::uint16_t>());
}

#if defined(__linux__)
constexpr std::size_t kHugePage = std::size_t{2} << 20;
#endif

}  // namespace

void* allocate_bytes(std::size_t bytes) {
  if (bytes == 0) return nullptr;
  void* p = ::operator new(bytes);
#if defined(__linux__)
  // The whole huge pages inside the block; memory the heap hands out again keeps its pages.
  const auto begin = (reinterpret_cast<std::uintptr_t>(p) + kHugePage - 1) / kHugePage * kHugePage;
  const auto end = (reinterpret_cast<std::uintptr_t>(p) + bytes) / kHugePage * kHugePage;
  if (end > begin) madvise(reinterpret_cast<void*>(begin), end - begin, MADV_HUGEPAGE);
#endif
  return p;
}

void free_bytes(void* p) {
  ::operator delete(p);
}

std::uint64_t default_max_modules() {
  // Half the memory for the new string at 9 bytes a module (a symbol and a parameter).
  return core::items_in_memory(2, 9);
}

Result derive(const ir::Program& p, const Options& o) {
  if (p.symbols.size() > 65536)
    throw DerivationError("the grammar has more than 65536 distinct modules");
  if (p.cpfg) return derive_cpfg(p, o);
  return narrow(p) ? run<std::uint8_t>(p, o) : run<std::uint16_t>(p, o);
}

String interpret(const ir::Program& p, const String& string, const Options& o) {
  return interpret_marked(p, string, o, nullptr);
}

String interpret(const ir::Program& p, const String& string, const Options& o,
                 std::vector<std::uint64_t>& modules) {
  return interpret_marked(p, string, o, &modules);
}

std::size_t String::size() const {
  return std::visit([](const auto& s) { return s.size(); }, s_);
}

std::size_t String::bytes() const {
  return std::visit([](const auto& s) { return s.bytes(); }, s_);
}

ir::SymbolId String::symbol(std::size_t i) const {
  return std::visit([i](const auto& s) { return static_cast<ir::SymbolId>(s.symbols[i]); }, s_);
}

void String::for_each(const ir::Program& p,
                      const std::function<void(ir::SymbolId, const double*)>& f) const {
  std::visit(
      [&](const auto& s) {
        const double* param = s.params.data();
        for (std::size_t i = 0; i < s.size(); ++i) {
          ir::SymbolId sym = s.symbols[i];
          f(sym, param);
          param += p.symbols[sym].arity;
        }
      },
      s_);
}

}  // namespace lsys::derive
