// Derivation throughput and memory: lsys on one thread and on all, against the limit of
// rewriting by copying (measured here) and the npm package lindenmayer 1.5.4 (bench/peer) on
// the same grammars, in the same run.
//
// Usage: derive_bench [--no-peer] [--examples DIR] [--peer DIR]
// Prints the copy limit and memcpy's bandwidth, then one row per grammar: modules, seconds
// and M modules/s for 1 and N threads, the share of the copy limit on one thread, peak bytes
// per module (both strings of the last step included), the peer's numbers and the ratios.
#include <algorithm>
#include <array>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <memory>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "lsys/compiler/compile.hpp"
#include "lsys/derive/derive.hpp"
#include "lsys/grow/grow.hpp"

namespace {

struct Case {
  const char* name;  // as bench/peer/lindenmayer.mjs knows it
  const char* file;
  std::uint32_t steps;
  const char* what;
};

constexpr Case kCases[] = {
    {"fig1-24a", "fig1-24a.lsys", 10, "D0L, ABOP Fig 1.24a"},
    {"honda", "fig2-06-honda.lsys", 18, "parametric, Honda (Fig 2.6)"},
    {"ternary", "fig2-08-ternary.lsys", 10, "parametric, ternary (Fig 2.8)"},
    {"signal", "fig1-31a.lsys", 30, "context-sensitive, Fig 1.31a"},
    {"stochastic", "fig1-27.lsys", 10, "stochastic D0L, Fig 1.27"},
};

struct Measure {
  std::uint64_t modules = 0;
  double seconds = 0;
  std::uint64_t peak_bytes = 0;
};

// The fastest of repeated runs (at least 3 and 0.5 s) of `run`, which returns its seconds.
template <typename F>
double fastest(F&& run) {
  double best = 1e30, spent = 0;
  for (int k = 0; k < 3 || (spent < 0.5 && k < 10000); ++k) {
    const double s = run();
    spent += s;
    best = std::min(best, s);
  }
  return best;
}

// The wall-clock seconds of f().
template <typename F>
double timed(F&& f) {
  const auto start = std::chrono::steady_clock::now();
  f();
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

// The fastest of repeated derivations.
Measure measure(const lsys::ir::Program& p, std::uint32_t steps, unsigned threads) {
  Measure best;
  best.seconds = 1e30;
  fastest([&] {
    lsys::grow::Options o;
    o.derive.steps = steps;
    o.derive.seed = p.seed;
    o.derive.threads = threads;
    lsys::derive::Result r = lsys::grow::derive(p, o);
    if (r.stats.seconds < best.seconds)
      best = {r.stats.modules, r.stats.seconds, r.stats.peak_bytes};
    return r.stats.seconds;
  });
  return best;
}

// The limit of rewriting by copying, on one thread: Fig 1.24a's D0L (F -> FF,
// X -> F-[[X]+X]+F[+FX]-X) stepped by a bare loop over one-byte modules, a size pass and then
// one fixed-size block copy a module (the output padded for the overrun), timed on its step
// to n = 10 (M modules/s of that step's output, the same string as the grammar's row); and
// memcpy's bandwidth (GB/s, bytes read) over 256 MiB.
struct CopyLimit {
  double modules_per_second = 0, memcpy_bytes_per_second = 0;
};
CopyLimit copy_limit() {
  constexpr std::size_t kBlock = 32;
  std::array<std::array<char, kBlock>, 256> block{};
  std::array<std::size_t, 256> length{};
  for (std::size_t c = 0; c < 256; ++c) {
    block[c][0] = static_cast<char>(c);
    length[c] = 1;
  }
  for (const auto& [from, to] : {std::pair<char, std::string>{'F', "FF"},
                                 std::pair<char, std::string>{'X', "F-[[X]+X]+F[+FX]-X"}}) {
    const auto c = static_cast<unsigned char>(from);
    std::copy(to.begin(), to.end(), block[c].begin());
    length[c] = to.size();
  }
  struct Text {
    std::unique_ptr<char[]> data;
    std::size_t size = 0;
  };
  auto step = [&](const Text& in) {
    Text out;
    for (std::size_t i = 0; i < in.size; ++i)
      out.size += length[static_cast<unsigned char>(in.data[i])];
    out.data.reset(new char[out.size + kBlock]);
    char* o = out.data.get();
    for (std::size_t i = 0; i < in.size; ++i) {
      const auto c = static_cast<unsigned char>(in.data[i]);
      std::memcpy(o, block[c].data(), kBlock);
      o += length[c];
    }
    return out;
  };
  Text s{std::unique_ptr<char[]>(new char[1]{'X'}), 1};
  for (int n = 1; n < 10; ++n) s = step(s);
  volatile char sink = 0;
  std::size_t modules = 0;
  const double last = fastest([&] {
    return timed([&] {
      const Text t = step(s);
      modules = t.size;
      sink = t.data[t.size / 2];
    });
  });
  constexpr std::size_t kCopied = std::size_t{1} << 28;  // past any cache
  std::vector<char> from(kCopied, 'F'), to(kCopied);
  const double bytes = fastest([&] {
    return timed([&] {
      std::memcpy(to.data(), from.data(), kCopied);
      sink = to[kCopied / 3];
    });
  });
  return {static_cast<double>(modules) / last, static_cast<double>(kCopied) / bytes};
}

struct Peer {
  bool ok = false;
  std::uint64_t modules = 0;
  double seconds = 0;
};

Peer run_peer(const std::string& dir, const char* name) {
  Peer peer;
  std::string cmd = fmt::format("'{}/run.sh' {} 2>/dev/null", dir, name);
  FILE* f = popen(cmd.c_str(), "r");
  if (!f) return peer;
  char line[512];
  std::string out;
  while (fgets(line, sizeof line, f)) out += line;
  if (pclose(f) != 0) return peer;
  unsigned long long modules = 0;
  double seconds = 0;
  std::size_t m = out.find("\"modules\":"), s = out.find("\"seconds\":");
  if (m == std::string::npos || s == std::string::npos) return peer;
  if (std::sscanf(out.c_str() + m + 10, "%llu", &modules) != 1 ||
      std::sscanf(out.c_str() + s + 10, "%lf", &seconds) != 1)
    return peer;
  peer.ok = seconds > 0;
  peer.modules = modules;
  peer.seconds = seconds;
  return peer;
}

}  // namespace

int main(int argc, char** argv) {
  std::string examples = LSYS_EXAMPLES_DIR;
  std::string peer_dir = LSYS_PEER_DIR;
  bool peer = true;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--no-peer")
      peer = false;
    else if (a == "--examples" && i + 1 < argc)
      examples = argv[++i];
    else if (a == "--peer" && i + 1 < argc)
      peer_dir = argv[++i];
    else {
      std::cerr << "usage: derive_bench [--no-peer] [--examples DIR] [--peer DIR]\n";
      return 2;
    }
  }
  unsigned all = std::max(1u, std::thread::hardware_concurrency());
  fmt::print(
      "lsys derivation benchmark ({} cores); throughput in M modules/s of the final "
      "string\n\n",
      all);
  const CopyLimit limit = copy_limit();
  const double limit_m = limit.modules_per_second / 1e6;
  fmt::print(
      "copy limit: {:.0f} M modules/s (Fig 1.24a to n = 10 by block copies on one thread); "
      "memcpy {:.1f} GB/s\n\n",
      limit_m, limit.memcpy_bytes_per_second / 1e9);
  fmt::print("{:<11} {:>10} {:>9} {:>8} {:>9} {:>8} {:>8} {:>7} | {:>10} {:>9} {:>8} {:>7}\n",
             "grammar", "modules", "1 thread", "M/s", fmt::format("{} thr", all), "M/s", "of limit",
             "B/mod", "peer mods", "peer s", "M/s", "ratio");
  for (const Case& c : kCases) {
    lsys::Compilation comp = lsys::compile_file(examples + "/" + c.file);
    if (!comp.program) {
      comp.diagnostics.render(std::cerr, comp.sources);
      return 65;
    }
    Measure one = measure(*comp.program, c.steps, 1);
    Measure many = measure(*comp.program, c.steps, all);
    double m1 = static_cast<double>(one.modules) / one.seconds / 1e6;
    double mn = static_cast<double>(many.modules) / many.seconds / 1e6;
    double bpm = static_cast<double>(one.peak_bytes) / static_cast<double>(one.modules);
    std::string peer_cols = fmt::format("{:>10} {:>9} {:>8} {:>7}", "-", "-", "-", "-");
    if (peer) {
      Peer p = run_peer(peer_dir, c.name);
      if (p.ok) {
        double mp = static_cast<double>(p.modules) / p.seconds / 1e6;
        peer_cols =
            fmt::format("{:>10} {:>9.4f} {:>8.2f} {:>6.1f}x", p.modules, p.seconds, mp, m1 / mp);
      }
    }
    fmt::print("{:<11} {:>10} {:>9.5f} {:>8.1f} {:>9.5f} {:>8.1f} {:>8.3f} {:>7.2f} | {}\n", c.name,
               one.modules, one.seconds, m1, many.seconds, mn, m1 / limit_m, bpm, peer_cols);
  }
  fmt::print(
      "\nof limit = lsys single-thread throughput / the copy limit. ratio = lsys "
      "single-thread throughput / peer throughput. B/mod = peak bytes of the live strings "
      "per module of the result.\n");
  return 0;
}
