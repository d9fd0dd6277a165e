// Radii that obey the tree. Where a branch is thinner than the cloud resolves, its fitted
// section is as wide as the scan's noise whatever the branch's own radius, and twigs come out
// several times too thick (their volume with them). Such radii are bounded by the pipe model
// (Shinozaki et al. 1964): a branch's cross-sectional area is in proportion to what it
// carries, measured as in SimpleTree (Hackenberg et al. 2015) by the length of skeleton
// above it, L (its own edge and everything beyond), so r = a · sqrt(L). The constant a is the
// tree's own: fitted by weighted least squares of log r - log L / 2 over the nodes measured
// from points enough that noise does not inflate them (radius at least `measured`), each
// weighted by its edge's length, with nodes more than kTrim robust deviations off the first
// fit left out of the second. Then:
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

struct Sample {
  double c, w;  // log r - log L / 2, weight
};

double weighted_mean(const std::vector<Sample>& s) {
  double sw = 0, sc = 0;
  for (const Sample& p : s) sw += p.w, sc += p.w * p.c;
  return sc / sw;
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
      samples.push_back({std::log(s[i].radius) - std::log(carried[i]) / 2, edge[i]});
  if (samples.empty()) return t;
  const double first = weighted_mean(samples);
  std::vector<double> off;
  for (const Sample& p : samples) off.push_back(std::abs(p.c - first));
  const double spread = kMadToDeviation * median(off);
  std::erase_if(samples, [&](const Sample& p) { return std::abs(p.c - first) > kTrim * spread; });
  t.a = std::exp(samples.empty() ? first : weighted_mean(samples));
  t.fitted = true;
  t.fitted_nodes = samples.size();
  for (const std::size_t i : order) {
    const double model = t.a * std::sqrt(carried[i]);
    double r = s[i].radius;
    if (r < resolved) r = r > 0 ? std::min(r, model) : model;
    if (i > 0) r = std::min(r, s[parent_of(s, i)].radius);
    if (r < s[i].radius || s[i].radius <= 0) ++t.bounded;
    s[i].radius = r;
  }
  return t;
}

}  // namespace lsys::extract
