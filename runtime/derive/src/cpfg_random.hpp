// cpfg's random sequences and the other effects of its expressions, for the cpfg engine
// (cpfg.hpp): drand48's generator, ran() and nran() as cpfg draws them, srand(), printf()
// and func().
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "cpfg_curve.hpp"
#include "cpfg_files.hpp"
#include "cpfg_function.hpp"
#include "lsys/ir/program.hpp"

namespace lsys::derive {

// cpfg's printf and fprintf: each conversion of the format takes the next value (integer
// conversions its integer part); printf writes the text to standard error.
std::string cpfg_format(const std::string& format, const double* values, std::uint32_t n);

constexpr std::uint64_t kMask48 = (std::uint64_t{1} << 48) - 1;

// The 48-bit linear congruential generator of drand48 and erand48.
struct Rand48 {
  std::uint64_t x;
  // The state srand48(seed) leaves: {0x330E, seed & 0xFFFF, (seed >> 16) & 0xFFFF}.
  static Rand48 seeded(std::uint64_t seed) { return {(seed & 0xFFFFFFFFULL) << 16 | 0x330E}; }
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
  // bran(a, b): a Beta draw by cpfg's rejection method (Cheng's), two non-zero draws a try.
  double beta(double a, double b) {
    const double s = a + b;
    const double m = a < b ? a : b;
    const double lambda = m <= 1 ? m : std::sqrt(((2 * a) * b - s) / (s - 2));
    const double u = a + lambda;
    double y = 0;
    for (int tries = 0; tries < kMaxTries; ++tries) {
      double u1 = 0, u2 = 0;
      do u1 = uniform();
      while (u1 == 0);
      do u2 = uniform();
      while (u2 == 0);
      const double v = (1 / lambda) * std::log(u1 / (1 - u1));
      y = a * std::exp(v);
      const double left = (s * std::log(s / (b + y)) + u * v) - std::log(4.0);
      if (!(left < std::log((u1 * u1) * u2))) break;
    }
    return y / (b + y);
  }
  // biran(n, p): how many of n draws (n's integer part) are at most p.
  double binomial(double n, double p) {
    const double count = std::isnan(n) ? 0 : std::clamp(std::trunc(n), 0.0, 1e7);
    double hits = 0;
    for (double k = 0; k < count; ++k) hits += uniform() <= p ? 1 : 0;
    return hits;
  }
  // A rejection loop that has not accepted by then never will in reasonable time (arguments
  // no Beta distribution has); its last draw is taken.
  static constexpr int kMaxTries = 1'000'000;

  void seed(double value) {
    const double whole = std::isfinite(value) && std::fabs(value) < 1e18 ? value : 0;
    r = Rand48::seeded(static_cast<std::uint64_t>(static_cast<std::int64_t>(whole)));
    iset = 0;
  }
  static void print(const std::string& format, const double* values, std::uint32_t n) {
    std::fputs(cpfg_format(format, values, n).c_str(), stderr);
  }
  bool stopped = false;  // stop() was called
  // cpfg's files (cpfg_files.hpp), when the derivation has them.
  CpfgFiles* files = nullptr;
  double open(const std::string& name, const std::string& mode) {
    return files ? files->open(name, mode) : -1;
  }
  void file_print(double file, const std::string& format, const double* values, std::uint32_t n) {
    if (files) files->print(file, cpfg_format(format, values, n));
  }
  void close(double file) {
    if (files) files->close(file);
  }
  // fscanf into s's targets; `offsets` holds the offset of each target that is an element.
  double scan(double file, const ir::Program::Scan& s, const std::string& format, double* vars,
              const double* offsets) {
    if (!files) return -1;
    double values[10];
    const std::size_t n = std::min<std::size_t>(s.targets.size(), 10);
    const double read = files->scan(file, format, values, n);
    for (std::size_t k = 0, element = 0; k < n; ++k) {
      const std::size_t at =
          s.targets[k] + (s.element[k] ? static_cast<std::size_t>(offsets[element++]) : 0);
      if (static_cast<double>(k) < read) vars[at] = values[k];
    }
    return read;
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
