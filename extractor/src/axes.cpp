#include "axes.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "lsys/core/error.hpp"

namespace lsys::extract {
namespace {

// A direction from a vector shorter than this is none.
constexpr double kNoLength = 1e-12;

const Eigen::Vector3d& position(const Tree& tree, std::size_t skeleton) {
  return tree.skeleton[skeleton].position;
}

Eigen::Vector3d chord(const Tree& tree, std::size_t node) {
  return tree.segments[node - 1].frame.col(0);
}

// What each node's subtree carries: its incoming segment's length and its children's.
std::vector<double> carried_lengths(const Tree& tree) {
  std::vector<double> carried(tree.nodes.size(), 0);
  for (std::size_t k = tree.nodes.size(); k-- > 1;) {
    carried[k] += tree.segments[k - 1].length;
    carried[static_cast<std::size_t>(tree.nodes[k].parent)] += carried[k];
  }
  return carried;
}

// The child of node k that carries the most, then the one nearest to k's own direction.
std::size_t main_child(const Tree& tree, const std::vector<double>& carried, std::size_t k) {
  const Eigen::Vector3d along = k == 0 ? Eigen::Vector3d::UnitZ() : chord(tree, k);
  std::size_t best = 0;
  for (std::size_t c : tree.nodes[k].children)
    if (best == 0 || carried[c] > carried[best] ||
        (carried[c] == carried[best] && chord(tree, c).dot(along) > chord(tree, best).dot(along)))
      best = c;
  return best;
}

// The part of axis a from point i to point j (both included), its arc from 0.
Axis piece(const Axis& a, std::size_t i, std::size_t j) {
  Axis out;
  out.order = a.order;
  for (std::size_t k = i; k <= j; ++k) {
    out.points.push_back(a.points[k]);
    out.arc.push_back(a.arc[k] - a.arc[i]);
    out.radius.push_back(a.radius[k]);
    out.nodes.push_back(a.nodes[k]);
  }
  return out;
}

void carry(std::vector<Axis>& axes) {
  for (Axis& a : axes) a.carried = 0;
  for (std::size_t k = axes.size(); k-- > 0;) {
    axes[k].carried += axes[k].length();
    if (axes[k].parent >= 0)
      axes[static_cast<std::size_t>(axes[k].parent)].carried += axes[k].carried;
  }
}

struct Start {
  std::size_t node;  // the topological node the axis's first segment ends at
  std::ptrdiff_t parent;
  double position;
};

}  // namespace

std::vector<Axis> axes_of(const Tree& tree) {
  if (tree.segments.empty()) throw core::InputError("the tree has no branch to write a grammar of");
  const std::vector<double> carried = carried_lengths(tree);
  const Eigen::Vector3d root = position(tree, tree.nodes[0].skeleton);
  std::vector<Axis> axes;
  std::vector<Start> starts{{main_child(tree, carried, 0), -1, 0}};
  for (std::size_t c : tree.nodes[0].children)
    if (c != starts.front().node) starts.push_back({c, 0, 0});
  for (std::size_t next = 0; next < starts.size(); ++next) {
    const Start start = starts[next];
    Axis a;
    a.parent = start.parent;
    a.position = start.position;
    a.order = start.parent < 0 ? 0 : axes[static_cast<std::size_t>(start.parent)].order + 1;
    const std::size_t index = axes.size();
    for (std::size_t c = start.node;;) {
      for (std::size_t s : tree.segments[c - 1].path) {
        const Eigen::Vector3d p = position(tree, s) - root;
        if (!a.points.empty() && s == tree.segments[c - 1].path.front()) continue;
        a.arc.push_back(a.points.empty() ? 0 : a.arc.back() + (p - a.points.back()).norm());
        a.points.push_back(p);
        a.radius.push_back(tree.skeleton[s].radius);
        a.nodes.push_back(s);
      }
      if (tree.nodes[c].children.empty()) break;
      const std::size_t m = main_child(tree, carried, c);
      for (std::size_t k : tree.nodes[c].children)
        if (k != m) starts.push_back({k, static_cast<std::ptrdiff_t>(index), a.arc.back()});
      c = m;
    }
    a.radius.front() = tree.segments[start.node - 1].radius;
    axes.push_back(std::move(a));
    if (start.parent >= 0) axes[static_cast<std::size_t>(start.parent)].children.push_back(index);
  }
  carry(axes);
  for (Axis& a : axes)
    std::stable_sort(a.children.begin(), a.children.end(), [&](std::size_t x, std::size_t y) {
      return axes[x].position < axes[y].position;
    });
  return axes;
}

namespace {

Eigen::Vector3d offset(const Axis& a, std::size_t i, std::size_t k, const Eigen::Vector3d& chord) {
  Eigen::Vector3d d = a.points[k] - a.points[i];
  const double c2 = chord.squaredNorm();
  return c2 > kNoLength * kNoLength ? Eigen::Vector3d(d - d.dot(chord) / c2 * chord) : d;
}

double arc_shape(const Axis& a, std::size_t i, std::size_t j, std::size_t k) {
  const double span = a.arc[j] - a.arc[i];
  const double t = span > 0 ? (a.arc[k] - a.arc[i]) / span : 0;
  return 4 * t * (1 - t);
}

}  // namespace

ArcFit fit_arc(const Axis& a, std::size_t i, std::size_t j) {
  const Eigen::Vector3d chord = a.points[j] - a.points[i];
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = i; k <= j; ++k) mean += offset(a, i, k, chord);
  ArcFit f;
  if (mean.norm() <= kNoLength) return f;
  f.side = mean.normalized();
  double gd = 0, gg = 0;
  for (std::size_t k = i; k <= j; ++k) {
    const double g = arc_shape(a, i, j, k);
    gd += g * offset(a, i, k, chord).dot(f.side);
    gg += g * g;
  }
  f.sagitta = gg > 0 ? std::max(0.0, gd / gg) : 0;
  return f;
}

Stray stray(const Axis& a, std::size_t i, std::size_t j, double tolerance) {
  const Eigen::Vector3d chord = a.points[j] - a.points[i];
  const ArcFit f = fit_arc(a, i, j);
  Stray out{i, 0};
  double worst = 0;
  for (std::size_t k = i + 1; k < j; ++k) {
    const double r = (offset(a, i, k, chord) - f.sagitta * arc_shape(a, i, j, k) * f.side).norm();
    if (r > worst) worst = r, out.at = k;
    if (r > tolerance) out.length += (a.arc[k + 1] - a.arc[k - 1]) / 2;
  }
  return out;
}

std::vector<Axis> split_axes(const std::vector<Axis>& axes,
                             const std::vector<std::vector<std::size_t>>& cuts) {
  std::vector<Axis> out;
  std::vector<std::vector<std::size_t>> pieces(axes.size());  // of each axis, in out
  std::vector<std::vector<double>> starts(axes.size());       // their positions on it
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const Axis& a = axes[k];
    std::vector<std::size_t> at{0};
    at.insert(at.end(), cuts[k].begin(), cuts[k].end());
    at.push_back(a.points.size() - 1);
    for (std::size_t i = 0; i + 1 < at.size(); ++i) {
      Axis p = piece(a, at[i], at[i + 1]);
      p.origin = k;
      if (i > 0) {
        p.parent = static_cast<std::ptrdiff_t>(out.size() - 1);
        p.position = out.back().length();
      } else if (a.parent >= 0) {
        const auto parent = static_cast<std::size_t>(a.parent);
        const std::vector<double>& s = starts[parent];
        const auto on = static_cast<std::size_t>(
            std::upper_bound(s.begin() + 1, s.end(), a.position) - s.begin() - 1);
        p.parent = static_cast<std::ptrdiff_t>(pieces[parent][on]);
        p.position = a.position - s[on];
      }
      pieces[k].push_back(out.size());
      starts[k].push_back(a.arc[at[i]]);
      if (p.parent >= 0) out[static_cast<std::size_t>(p.parent)].children.push_back(out.size());
      out.push_back(std::move(p));
    }
  }
  carry(out);
  return out;
}

Eigen::Vector3d point_at(const Axis& a, double s) {
  s = std::clamp(s, 0.0, a.length());
  const auto i =
      static_cast<std::size_t>(std::upper_bound(a.arc.begin(), a.arc.end(), s) - a.arc.begin());
  if (i >= a.arc.size()) return a.points.back();
  if (i == 0) return a.points.front();
  const double span = a.arc[i] - a.arc[i - 1];
  const double t = span > 0 ? (s - a.arc[i - 1]) / span : 0;
  return a.points[i - 1] + t * (a.points[i] - a.points[i - 1]);
}

Eigen::Vector3d direction(const Axis& a, double from, double to) {
  Eigen::Vector3d d = point_at(a, to) - point_at(a, from);
  if (d.norm() < kNoLength) d = a.points.back() - a.points.front();
  return d.norm() < kNoLength ? Eigen::Vector3d::UnitZ() : Eigen::Vector3d(d.normalized());
}

}  // namespace lsys::extract
