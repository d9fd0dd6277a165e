// Radii that obey the tree. Where a branch is thinner than the cloud resolves, its fitted
// section is as wide as the scan's noise whatever the branch's own radius, and twigs come out
// several times too thick (their volume with them). Such radii are bounded by the tree's own
// allometry: a branch's radius grows with what it carries, measured as in SimpleTree
// (Hackenberg et al. 2015) by the length of skeleton above it, L (its own edge and everything
// beyond), as r = a · L^b. The pipe model (Shinozaki et al. 1964: area in proportion to what
// is carried) has b = 1/2; trees and grammars depart from it (twigs of one width whatever
// they carry), so a and b are the tree's own: fitted by weighted least squares of log r
// against log L over the nodes measured from points enough that noise does not inflate them
// (radius at least `measured`), each weighted by its edge's length, with nodes more than
// kTrim robust deviations off the first fit left out of the second. b is 1/2 where those
// nodes carry lengths too alike to fit it. Then:
// - a node thinner than `resolved` takes at most the model's radius (never more than it was
//   measured: the model bounds what the cloud cannot see, it does not thicken it);
// - a thicker node keeps its radius;
// - no node is thicker than its parent.
// A tree with no node measured well enough keeps its radii.
#include <algorithm>
#include <cmath>
#include <vector>

#include "chains.hpp"
#include "refine.hpp"
#include "section.hpp"
#include "stages.hpp"

namespace lsys::extract {
namespace {

// The second fit leaves out residuals past 3 robust deviations (of log radius).
constexpr double kTrim = 3;
// A node is an outlier of the first fit past kTrim robust deviations, but never within 1% of
// the fitted radius.
constexpr double kMinSpread = 0.01;
// The exponent is fitted where the lengths carried by the measured nodes spread by a factor
// 1.65 (a standard deviation of 0.5 in log L), and kept between a quarter and three quarters
// (about the pipe model's 1/2, which a noisy fit over a narrow range can leave far behind).
constexpr double kMinLogSpread = 0.5;
constexpr double kMinExponent = 0.25, kMaxExponent = 0.75;

struct Sample {
  double x, y, w;  // log L, log r, weight
};

// The weighted least-squares line y = c + b x through the samples, b in [kMinExponent,
// kMaxExponent], or the pipe model's 1/2 where the lengths carried span too little to fit it.
struct Line {
  double c = 0, b = 0.5;
};

Line fit(const std::vector<Sample>& s) {
  double sw = 0, sx = 0, sy = 0;
  for (const Sample& p : s) sw += p.w, sx += p.w * p.x, sy += p.w * p.y;
  const double mx = sx / sw, my = sy / sw;
  double sxx = 0, sxy = 0;
  for (const Sample& p : s)
    sxx += p.w * (p.x - mx) * (p.x - mx), sxy += p.w * (p.x - mx) * (p.y - my);
  Line l;
  if (sxx / sw >= kMinLogSpread * kMinLogSpread)
    l.b = std::clamp(sxy / sxx, kMinExponent, kMaxExponent);
  l.c = my - l.b * mx;
  return l;
}

}  // namespace

Taper correct_radii(std::vector<core::SkeletonNode>& s, double measured, double resolved) {
  Taper t;
  t.resolved = resolved;
  const std::size_t n = s.size();
  if (n < 2) return t;
  const auto children = child_lists(s);
  // The length carried: parents before children in `order`, summed from the tips down.
  std::vector<std::size_t> order{0};
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::size_t c : children[order[k]]) order.push_back(c);
  std::vector<double> edge(n, 0), carried(n, 0);
  for (std::size_t i = 1; i < n; ++i)
    edge[i] = (s[i].position - s[parent_of(s, i)].position).norm();
  for (std::size_t k = order.size(); k-- > 0;) {
    const std::size_t i = order[k];
    carried[i] += edge[i];
    if (i > 0) carried[parent_of(s, i)] += carried[i];
  }
  std::vector<Sample> samples;
  for (std::size_t i = 1; i < n; ++i)
    if (s[i].radius >= measured && edge[i] > 0)
      samples.push_back({std::log(carried[i]), std::log(s[i].radius), edge[i]});
  if (samples.empty()) return t;
  const Line first = fit(samples);
  const auto off = [&](const Sample& p) { return std::abs(p.y - first.c - first.b * p.x); };
  std::vector<double> offs;
  for (const Sample& p : samples) offs.push_back(off(p));
  const double spread = kMadToDeviation * median(offs);
  std::erase_if(samples,
                [&](const Sample& p) { return off(p) > kTrim * std::max(spread, kMinSpread); });
  const Line line = samples.empty() ? first : fit(samples);
  t.a = std::exp(line.c);
  t.exponent = line.b;
  t.fitted = true;
  t.fitted_nodes = samples.size();
  for (const std::size_t i : order) {
    const double model = t.a * std::pow(carried[i], t.exponent);
    double r = s[i].radius;
    if (r < resolved) r = r > 0 ? std::min(r, model) : model;
    if (i > 0) r = std::min(r, s[parent_of(s, i)].radius);
    if (r < s[i].radius || s[i].radius <= 0) ++t.bounded;
    s[i].radius = r;
  }
  return t;
}

}  // namespace lsys::extract
