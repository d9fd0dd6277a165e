// Keyed random draws: a stream depends only on its key, never on threads or the order of
// work, so any chunking and thread count give the same draws. mix64 is the finalizer of
// splitmix64 (Steele, Lea and Flood 2014); splitmix64(x) is one step of that generator.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

namespace lsys::core {

inline std::uint64_t mix64(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

inline std::uint64_t splitmix64(std::uint64_t x) {
  return mix64(x + 0x9e3779b97f4a7c15ULL);
}

// The stream keyed by (seed, step, position): the derivation engine's draws for the module
// at `position` in step `step`.
class Random {
 public:
  Random(std::uint64_t seed, std::uint64_t step, std::uint64_t position)
      : state_(mix64(mix64(seed + 0x9e3779b97f4a7c15ULL) ^ (step * 0xd1b54a32d192ed03ULL)) ^
               (position * 0x8cb92ba72f3d8dd7ULL)) {}

  std::uint64_t next() {
    state_ += 0x9e3779b97f4a7c15ULL;
    return mix64(state_);
  }
  // Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double normal() {
    double u = 1.0 - uniform();  // (0, 1]
    double v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(2.0 * M_PI * v);
  }

 private:
  std::uint64_t state_;
};

// The counter stream keyed by (seed, a, b): draw k is splitmix64(key + k), so any draw can be
// taken without the ones before it. The scanner's draws for ray b of station a, and for
// synthetic leaf b.
struct CounterStream {
  std::uint64_t key;
  CounterStream(std::uint64_t seed, std::uint64_t a, std::uint64_t b)
      : key(splitmix64(splitmix64(splitmix64(seed) ^ a) ^ b)) {}
  // Uniform in [0, 1).
  double uniform(std::uint64_t k) const {
    return static_cast<double>(splitmix64(key + k) >> 11) * 0x1.0p-53;
  }
  // Standard normal, from draws k and k + 1 (Box-Muller).
  double gaussian(std::uint64_t k) const {
    const double u1 = uniform(k), u2 = uniform(k + 1);
    return std::sqrt(-2 * std::log1p(-u1)) * std::cos(2 * std::numbers::pi * u2);
  }
};

}  // namespace lsys::core
