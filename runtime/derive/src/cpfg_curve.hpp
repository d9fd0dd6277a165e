// cpfg's curveX/Y/Z(id, t) and curveGAL(id) (its curveXYZ): a curve of the view file, sampled
// at `samples` evenly spaced parameters; t is the length along it (0 to 1) through that
// table of chords, curveGAL its total length. The default type is a uniform cubic B-spline
// over integer knots, u = 3 + tau (n - 3.000001); "bspline-endpoint" is clamped; "closed"
// repeats the first three points, "phantom" adds a reflected point at each end; "bezier" is
// a chain of cubic Bezier segments.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "cpfg_function.hpp"
#include "lsys/ir/program.hpp"

namespace lsys::derive {

class Curve {
 public:
  using Point = std::array<double, 3>;

  explicit Curve(const ir::CpfgCurve& c) : type_(c.type), q_(c.points) {
    using T = ir::CpfgCurve::Type;
    if (type_ == T::Closed && q_.size() >= 3) {
      const std::vector<Point> first(q_.begin(), q_.begin() + 3);
      q_.insert(q_.end(), first.begin(), first.end());
    }
    if (type_ == T::Phantom && q_.size() >= 3) {
      const std::size_t n = q_.size();
      q_.insert(q_.begin(), minus(twice(q_[0]), q_[1]));
      q_.push_back(minus(twice(q_[n]), q_[n - 1]));
    }
    const std::uint32_t samples = std::max<std::uint32_t>(c.samples, 2);
    Point last{};
    for (std::uint32_t i = 0; i < samples; ++i) {
      const Point p = at(static_cast<double>(i) / (samples - 1));
      if (i > 0)
        length_ +=
            std::sqrt(square(p[0] - last[0]) + square(p[1] - last[1]) + square(p[2] - last[2]));
      lengths_.push_back(length_);
      last = p;
    }
    if (length_ > 0)
      for (double& l : lengths_) l /= length_;
  }

  double length() const { return length_; }

  // Coordinate `axis` of the point at length t along the curve.
  double coordinate(int axis, double t) const {
    t = std::isnan(t) ? 0 : std::clamp(t, 0.0, 1.0);
    if (length_ <= 0) return at(0)[static_cast<std::size_t>(axis)];
    std::size_t low = 0, high = lengths_.size() - 1;
    while (high - low > 1) {
      const std::size_t mid = (low + high) / 2;
      (lengths_[mid] > t ? high : low) = mid;
    }
    const double span = lengths_[high] - lengths_[low];
    const double tau = (static_cast<double>(low) + (span > 0 ? (t - lengths_[low]) / span : 0)) /
                       static_cast<double>(lengths_.size() - 1);
    return at(tau)[static_cast<std::size_t>(axis)];
  }

 private:
  static double square(double v) { return v * v; }
  static Point twice(const Point& p) { return {2 * p[0], 2 * p[1], 2 * p[2]}; }
  static Point minus(const Point& a, const Point& b) {
    return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
  }

  Point at(double tau) const {
    const std::size_t n = q_.size();
    if (n <= 3) return {0, 0, 0};
    Point out{0, 0, 0};
    const auto add = [&](const Point& q, double w) {
      for (std::size_t k = 0; k < 3; ++k) out[k] += q[k] * w;
    };
    using T = ir::CpfgCurve::Type;
    if (type_ == T::Bezier) {
      const std::size_t segments = 1 + (n - 4) / 3;
      const auto count = static_cast<double>(segments);
      const auto c = std::min(static_cast<std::size_t>(tau / (1.000001 / count)), segments - 1);
      const double s = (tau - static_cast<double>(c) / count) * count / 1.000001;
      const double r = 1 - s;
      add(q_[3 * c], r * r * r);
      add(q_[3 * c + 1], 3 * s * r * r);
      add(q_[3 * c + 2], 3 * s * s * r);
      add(q_[3 * c + 3], s * s * s);
      return out;
    }
    if (type_ == T::Endpoint) {
      const double u = tau * (static_cast<double>(n) - 3.000001);
      for (std::size_t k = 0; k < n; ++k)
        add(q_[k], clamped_basis(static_cast<int>(k), 4, u, static_cast<int>(n)));
      return out;
    }
    const double u = 3 + tau * (static_cast<double>(n) - 3.000001);
    const auto i = std::min(static_cast<std::size_t>(u), n - 1);
    const double s = u - static_cast<double>(i);
    add(q_[i - 3], (1 - s) * (1 - s) * (1 - s) / 6);
    add(q_[i - 2], (3 * s * s * s - 6 * s * s + 4) / 6);
    add(q_[i - 1], (-3 * s * s * s + 3 * s * s + 3 * s + 1) / 6);
    add(q_[i], s * s * s / 6);
    return out;
  }

  ir::CpfgCurve::Type type_;
  std::vector<Point> q_;
  std::vector<double> lengths_;
  double length_ = 0;
};

}  // namespace lsys::derive
