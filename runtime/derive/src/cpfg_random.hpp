// cpfg's random sequences and the other effects of its expressions, for the cpfg engine
// (cpfg.hpp): drand48's generator, ran() and nran() as cpfg draws them, srand(), printf()
// and func().
#pragma once

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "cpfg_curve.hpp"
#include "cpfg_function.hpp"

namespace lsys::derive {

// cpfg's printf: each conversion of the format takes the next value (integer conversions its
// integer part), written to standard error.
void cpfg_print(const std::string& format, const double* values, std::uint32_t n);

constexpr std::uint64_t kMask48 = (std::uint64_t{1} << 48) - 1;

// The 48-bit linear congruential generator of drand48 and erand48.
struct Rand48 {
  std::uint64_t x;
  double next() {
    x = (0x5DEECE66DULL * x + 0xBULL) & kMask48;
    return std::ldexp(static_cast<double>(x), -48);
  }
};

// cpfg's sequence for ran() and nran(): erand48 from the state srand48(0) leaves, and the polar
// method with one value kept for the next call. Its flag starts at 10, not 0, so the first
// nran() returns the mean exactly. srand(x) restarts it as srand48(x) would.
struct CpfgRandom {
  Rand48 r{0x330E};
  int iset = 10;
  double gset = 0;
  double uniform() { return r.next(); }
  void seed(double value) {
    const double whole = std::isfinite(value) && std::fabs(value) < 1e18 ? value : 0;
    const auto x = static_cast<std::uint64_t>(static_cast<std::int64_t>(whole)) & 0xFFFFFFFFULL;
    r.x = x << 16 | 0x330E;
    iset = 0;
  }
  static void print(const std::string& format, const double* values, std::uint32_t n) {
    cpfg_print(format, values, n);
  }
  // func(id, x): the function id (from 1, its integer part); 0 for an id out of range.
  double function(double id, double x) const {
    if (!(id >= 1 && id < static_cast<double>(functions.size()) + 1)) return 0;
    return functions[static_cast<std::size_t>(id) - 1].value(x);
  }
  std::vector<SplineFunction> functions;
  // curveX/Y/Z(id, t) (axis 0, 1, 2) and curveGAL(id) (axis 3); 0 for an id out of range.
  double curve(std::uint32_t axis, double id, double t) const {
    if (!(id >= 1 && id < static_cast<double>(curves.size()) + 1)) return 0;
    const Curve& c = curves[static_cast<std::size_t>(id) - 1];
    return axis == 3 ? c.length() : c.coordinate(static_cast<int>(axis), t);
  }
  std::vector<Curve> curves;
  double normal() {
    if (iset != 0) {
      iset = 0;
      return gset;
    }
    double v1 = 0, v2 = 0, rsq = 0;
    do {
      v1 = 2.0 * uniform() - 1.0;
      v2 = 2.0 * uniform() - 1.0;
      rsq = v1 * v1 + v2 * v2;
    } while (rsq >= 1.0 || rsq == 0.0);
    const double fac = std::sqrt(-2.0 * std::log(rsq) / rsq);
    gset = v1 * fac;
    iset = 1;
    return v2 * fac;
  }
};

}  // namespace lsys::derive
