// Keyed random streams of the scanner: every draw depends only on its key, so results do
// not depend on threads or on the order of work.
#pragma once

#include <cmath>
#include <cstdint>
#include <numbers>

#include "lsys/core/random.hpp"

namespace lsys::scan::detail {

// The random stream of one ray: draw k is splitmix64(key + k), uniform in [0, 1).
struct RayStream {
  std::uint64_t key;
  RayStream(std::uint64_t seed, std::uint64_t station, std::uint64_t ray)
      : key(core::splitmix64(core::splitmix64(core::splitmix64(seed) ^ station) ^ ray)) {}
  double uniform(std::uint64_t k) const {
    return static_cast<double>(core::splitmix64(key + k) >> 11) * 0x1.0p-53;
  }
  double gaussian(std::uint64_t k) const {
    const double u1 = uniform(k), u2 = uniform(k + 1);
    return std::sqrt(-2 * std::log1p(-u1)) * std::cos(2 * std::numbers::pi * u2);
  }
};

}  // namespace lsys::scan::detail
