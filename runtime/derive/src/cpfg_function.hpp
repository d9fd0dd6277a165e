// cpfg's func(id, x) (its splinefun): a cubic B-spline with clamped integer knots through the
// function's control points, P(d) = sum P_k N_k,4(d (n - 2)) with half-open order-1 intervals,
// read as the y of the point whose x is within 0.001 of the x asked: the parameter bisected
// from 0.5 until it is. A function with more than 2 samples is read from a table of that many
// such values at evenly spaced x, linearly interpolated. x is clamped to [0, 1].
#pragma once

#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "lsys/ir/program.hpp"

namespace lsys::derive {

// The cubic B-spline basis N_k,order(u) over the clamped integer knots of `points` control
// points (0,0,0,0,1,...,points-3 four times), order-1 intervals half-open; a term with a zero
// denominator left out. cpfg's functions and clamped curves share it.
inline double clamped_basis(int k, int order, double u, int points) {
  const auto knot = [points](int j) -> double {
    return j < 4 ? 0 : j > points - 1 ? points - 3 : j - 3;
  };
  if (order == 1) return knot(k) <= u && u < knot(k + 1) ? 1 : 0;
  double s = 0;
  if (const double d = knot(k + order - 1) - knot(k); d != 0)
    s = (u - knot(k)) / d * clamped_basis(k, order - 1, u, points);
  if (const double d = knot(k + order) - knot(k + 1); d != 0)
    s += (knot(k + order) - u) / d * clamped_basis(k + 1, order - 1, u, points);
  return s;
}

class SplineFunction {
 public:
  explicit SplineFunction(const ir::CpfgFunction& f) : x_(f.x), y_(f.y) {
    if (f.samples > 2) {
      std::vector<double> table;
      for (std::int32_t i = 0; i < f.samples; ++i)
        table.push_back(value(static_cast<double>(i) / (f.samples - 1)));
      table_ = std::move(table);
    }
  }

  double value(double v) const {
    v = std::isnan(v) ? 0 : std::clamp(v, 0.0, 1.0);
    if (table_.empty()) return search(v);
    const double index = v * static_cast<double>(table_.size() - 1);
    const auto i = static_cast<std::size_t>(std::floor(index));
    if (i + 1 >= table_.size()) return table_.back();
    const double t = index - static_cast<double>(i);
    return (1 - t) * table_[i] + t * table_[i + 1];
  }

 private:
  // Bisection stops by then in cpfg wherever it stops at all (the halves reach the double's
  // precision); where cpfg would search for ever, the last point is taken.
  static constexpr int kMaxHalvings = 200;

  double search(double v) const {
    double low = 0, high = 1, y = 0;
    for (int k = 0; k < kMaxHalvings; ++k) {
      const double check = (low + high) / 2;
      const auto [x, py] = point(check);
      y = py;
      (x > v ? high : low) = check;
      if (std::fabs(x - v) <= 0.001) break;
    }
    return y;
  }

  std::pair<double, double> point(double d) const {
    const int n = static_cast<int>(x_.size()) - 1;
    const double u = d * (n - 2);
    double x = 0, y = 0;
    for (int k = 0; k <= n; ++k) {
      const double b = clamped_basis(k, 4, u, static_cast<int>(x_.size()));
      x += x_[k] * b;
      y += y_[k] * b;
    }
    return {x, y};
  }

  std::vector<double> x_, y_, table_;
};

}  // namespace lsys::derive
