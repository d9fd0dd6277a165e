// Derivation throughput and memory: lsys on one thread and on all, against the npm package
// lindenmayer 1.5.4 (bench/peer) on the same grammars, in the same run.
//
// Usage: derive_bench [--no-peer] [--examples DIR] [--peer DIR]
// Prints one row per grammar: modules, seconds and M modules/s for 1 and N threads, peak bytes
// per module (both strings of the last step included), the peer's numbers and the ratios.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <string>
#include <thread>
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

// The fastest of repeated derivations: at least 3 runs and 0.5 s.
Measure measure(const lsys::ir::Program& p, std::uint32_t steps, unsigned threads) {
  Measure best;
  best.seconds = 1e30;
  double spent = 0;
  for (int run = 0; run < 3 || (spent < 0.5 && run < 10000); ++run) {
    lsys::grow::Options o;
    o.derive.steps = steps;
    o.derive.seed = p.seed;
    o.derive.threads = threads;
    lsys::derive::Result r = lsys::grow::derive(p, o);
    spent += r.stats.seconds;
    if (r.stats.seconds < best.seconds)
      best = {r.stats.modules, r.stats.seconds, r.stats.peak_bytes};
  }
  return best;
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
  fmt::print("{:<11} {:>10} {:>9} {:>8} {:>9} {:>8} {:>7} | {:>10} {:>9} {:>8} {:>7}\n", "grammar",
             "modules", "1 thread", "M/s", fmt::format("{} thr", all), "M/s", "B/mod", "peer mods",
             "peer s", "M/s", "ratio");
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
    fmt::print("{:<11} {:>10} {:>9.5f} {:>8.1f} {:>9.5f} {:>8.1f} {:>7.2f} | {}\n", c.name,
               one.modules, one.seconds, m1, many.seconds, mn, bpm, peer_cols);
  }
  fmt::print(
      "\nratio = lsys single-thread throughput / peer throughput. B/mod = peak bytes of "
      "the live strings per module of the result.\n");
  return 0;
}
