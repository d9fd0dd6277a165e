// The fine skeleton: every cluster reached from the root becomes a skeleton node (breadth
// first) at its fitted section. A first fit of each cluster alone gives the axes (and the
// parts of merged sections, split_merged); the second fits a least-squares cylinder to each
// cluster with its parent and child where the branch is unbranched (three layers), starting
// from the axis through the first fits' centers.
#include <algorithm>
#include <queue>
#include <tuple>

#include "grid.hpp"
#include "stages.hpp"

namespace lsys::extract {
namespace {

using Vec = Eigen::Vector3d;

// An arc lies on a sibling's ring: 70% of its voxels between 0.5 and 1.25 radii from the
// sibling's axis (a ring of scan noise about the fitted circle, leaving out the sibling's
// inside and what lies beside it).
constexpr std::size_t kOnRingTenths = 7;
constexpr double kRingInner = 0.5;
constexpr double kRingOuter = 1.25;

// A part of a merged cluster is fitted when it holds 3 voxels (a circle's three points), and
// is the child's branch when its circle is at most 1.5 times as wide as the child's section
// plus 2 spacings (else it is the cluster's whole ring).
constexpr std::size_t kMinPartVoxels = 3;
constexpr double kPartWidth = 1.5;
constexpr double kPartSpacings = 2;
// Parts apart by 1.15 times the larger radius (so that neither centre lies in the other
// branch) and 2 spacings are branches of their own.
constexpr double kApartRadii = 1.15;
constexpr double kApartSpacings = 2;

// The unit axis at cluster c: from its parent's centroid to its children's mean.
Vec axis(const std::vector<Cluster>& clusters, const Cluster& c) {
  Vec from = c.parent != kNone ? clusters[c.parent].centroid : c.centroid;
  Vec to = c.centroid;
  if (!c.children.empty()) {
    to = Vec::Zero();
    for (std::uint32_t k : c.children) to += clusters[k].centroid;
    to /= static_cast<double>(c.children.size());
  }
  Vec a = to - from;
  return a.norm() > 0 ? a.normalized() : Vec::UnitZ();
}

// The clusters reached from the root: root first, breadth first.
std::vector<std::uint32_t> breadth_first(const Slices& s) {
  std::vector<std::uint32_t> order{s.root};
  for (std::size_t k = 0; k < order.size(); ++k)
    for (std::uint32_t c : s.clusters[order[k]].children) order.push_back(c);
  return order;
}

// Cluster `from` moves into `into` when most of its voxels lie on `ring` across axis a.
bool on_ring(const Voxels& vox, const Cluster& from, const Section& ring, const Vec& a) {
  std::size_t on = 0;
  for (std::uint32_t v : from.voxels) {
    const Vec d = vox.centers[v] - ring.center;
    const double across = (d - d.dot(a) * a).norm();
    on += across > kRingInner * ring.radius && across < kRingOuter * ring.radius;
  }
  return !(10 * on < kOnRingTenths * from.voxels.size());
}

// Where a stem's layer comes apart into arcs (a sparse or shaded scan, a whorl), the arcs are
// sibling clusters; left apart, each would start a chain through part of the stem, side by
// side. From the root up, a cluster whose voxels lie on the ring of a larger sibling's fitted
// circle joins that sibling.
void merge_arcs(Slices& s, const PointSource& from, std::vector<Section>& first) {
  std::vector<Cluster>& clusters = s.clusters;
  std::vector<std::uint32_t> queue{s.root};
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const std::uint32_t c = queue[q];
    std::vector<std::uint32_t> kids = clusters[c].children;
    std::stable_sort(kids.begin(), kids.end(), [&](std::uint32_t a, std::uint32_t b) {
      return clusters[a].voxels.size() > clusters[b].voxels.size();
    });
    std::vector<std::uint32_t> grown;
    // Across the stem's axis at c: an arc's own axis leans towards its side.
    const Vec a = axis(clusters, clusters[c]);
    std::vector<Section> rings(kids.size());
    for (std::size_t g = 1; g < kids.size(); ++g) {
      Cluster& arc = clusters[kids[g]];
      for (std::size_t h = 0; h < g; ++h) {
        Cluster& into = clusters[kids[h]];
        if (into.voxels.empty() || into.layer != arc.layer) continue;
        if (!rings[h].fitted) rings[h] = fit_alone(from, into.voxels, a);
        if (!rings[h].fitted || !on_ring(from.vox, arc, rings[h], a)) continue;
        for (std::uint32_t v : arc.voxels) s.cluster_of[v] = kids[h], into.voxels.push_back(v);
        for (std::uint32_t k : arc.children)
          clusters[k].parent = kids[h], into.children.push_back(k);
        arc.voxels.clear();
        arc.children.clear();
        std::erase(clusters[c].children, kids[g]);
        grown.push_back(kids[h]);
        rings[h] = fit_alone(from, into.voxels, a);
        break;
      }
    }
    std::sort(grown.begin(), grown.end());
    grown.erase(std::unique(grown.begin(), grown.end()), grown.end());
    for (std::uint32_t g : grown) {
      Cluster& k = clusters[g];
      recentre(from.vox, k);
      first[g] = fit_alone(from, k.voxels, axis(clusters, k));
    }
    for (std::uint32_t k : clusters[c].children) queue.push_back(k);
  }
}

// Each voxel of cluster c's `voxels` labelled with the index in `kids` of the child nearest
// over the graph, from the voxels that touch a child (kids.size(): unreached). `slot`: a
// voxel's index in `voxels`, for every voxel of c.
std::vector<std::size_t> nearest_child(const Slices& s, const Graph& graph, const Bridges& bridges,
                                       std::uint32_t c, const std::vector<std::uint32_t>& kids,
                                       const std::vector<std::uint32_t>& voxels,
                                       const std::vector<std::uint32_t>& slot) {
  std::vector<double> d(voxels.size(), kInf);
  std::vector<std::size_t> label(voxels.size(), kids.size());
  using Item = std::tuple<double, std::uint32_t, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  for (std::uint32_t i = 0; i < voxels.size(); ++i)
    each_edge(graph, bridges, voxels[i], [&](std::uint32_t j, double w) {
      const auto k = std::find(kids.begin(), kids.end(), s.cluster_of[j]) - kids.begin();
      if (k < static_cast<std::ptrdiff_t>(kids.size()))
        queue.emplace(w, i, static_cast<std::size_t>(k));
    });
  while (!queue.empty()) {
    const auto [di, i, k] = queue.top();
    queue.pop();
    if (di >= d[i]) continue;
    d[i] = di, label[i] = k;
    each_edge(graph, bridges, voxels[i], [&, at = di, kid = k](std::uint32_t j, double w) {
      if (s.cluster_of[j] == c && at + w < d[slot[j]]) queue.emplace(at + w, slot[j], kid);
    });
  }
  return label;
}

// Which of the parts of cluster c (one per child in `kids`) go together: parts whose fitted
// centres are close, and each part that is no branch's with the nearest part that is.
UnionFind group_parts(const Slices& s, const PointSource& from, const std::vector<Section>& first,
                      std::uint32_t c, const std::vector<std::uint32_t>& kids,
                      const std::vector<std::vector<std::uint32_t>>& part, double spacing) {
  // A branch, not a tip's fragment: at least two layers go on from it.
  auto branch = [&](std::uint32_t k) {
    return std::any_of(s.clusters[k].children.begin(), s.clusters[k].children.end(),
                       [&](std::uint32_t g) { return !s.clusters[g].children.empty(); });
  };
  const Vec start = s.clusters[s.clusters[c].parent].centroid;
  std::vector<Section> fit(kids.size());
  std::vector<char> usable(kids.size(), 0);
  for (std::size_t k = 0; k < kids.size(); ++k) {
    if (part[k].size() < kMinPartVoxels || !branch(kids[k])) continue;
    const Vec a = first[kids[k]].center - start;
    fit[k] =
        fit_alone(from, part[k], a.norm() > 0 ? a.normalized() : axis(s.clusters, s.clusters[c]));
    usable[k] = fit[k].fitted &&
                fit[k].radius < kPartWidth * first[kids[k]].radius + kPartSpacings * spacing;
  }
  UnionFind together(kids.size());
  for (std::size_t g = 0; g < kids.size(); ++g)
    for (std::size_t h = g + 1; h < kids.size(); ++h)
      if (usable[g] && usable[h] &&
          (fit[g].center - fit[h].center).norm() <
              std::max(kApartRadii * std::max(fit[g].radius, fit[h].radius),
                       kApartSpacings * spacing))
        together.unite(static_cast<std::uint32_t>(g), static_cast<std::uint32_t>(h));
  for (std::size_t g = 0; g < kids.size(); ++g) {
    if (usable[g]) continue;
    std::size_t best = kids.size();
    double near = kInf;
    for (std::size_t h = 0; h < kids.size(); ++h) {
      const double dist = (first[kids[h]].center - first[kids[g]].center).norm();
      if (usable[h] && dist < near) near = dist, best = h;
    }
    together.unite(static_cast<std::uint32_t>(g),
                   static_cast<std::uint32_t>(best < kids.size() ? best : 0));
  }
  return together;
}

// Cluster c split into one cluster per group of its parts; the group of the first part keeps
// c's index, and c keeps the voxels no child reaches.
void split_cluster(Slices& s, const PointSource& from, std::vector<Section>& first, std::uint32_t c,
                   const std::vector<std::uint32_t>& kids, const std::vector<std::uint32_t>& voxels,
                   const std::vector<std::size_t>& label,
                   const std::vector<std::vector<std::uint32_t>>& part, UnionFind& together) {
  std::vector<Cluster>& clusters = s.clusters;
  std::vector<std::uint32_t> cluster_of_group(kids.size(), kNone);
  cluster_of_group[together.find(0)] = c;
  const std::uint32_t parent = clusters[c].parent;
  for (std::uint32_t g = 0; g < kids.size(); ++g) {
    if (together.find(g) != g || g == together.find(0)) continue;
    cluster_of_group[g] = static_cast<std::uint32_t>(clusters.size());
    clusters.push_back({clusters[c].layer, {}, Vec::Zero(), parent, {}});
    clusters[parent].children.push_back(cluster_of_group[g]);
    first.emplace_back();
  }
  for (std::size_t g = 0; g < kids.size(); ++g) {
    const std::uint32_t to = cluster_of_group[together.find(static_cast<std::uint32_t>(g))];
    if (to != c) std::erase(clusters[c].children, kids[g]);
    clusters[kids[g]].parent = to;
    if (to != c) clusters[to].children.push_back(kids[g]);
  }
  clusters[c].voxels.clear();
  for (std::size_t g = 0; g < kids.size(); ++g) {
    const std::uint32_t to = cluster_of_group[together.find(static_cast<std::uint32_t>(g))];
    for (std::uint32_t v : part[g]) s.cluster_of[v] = to, clusters[to].voxels.push_back(v);
  }
  for (std::uint32_t i = 0; i < voxels.size(); ++i)
    if (label[i] == kids.size()) clusters[c].voxels.push_back(voxels[i]);  // unreached
  for (std::size_t g = 0; g < kids.size(); ++g) {
    const std::uint32_t r = together.find(static_cast<std::uint32_t>(g));
    if (r != g) continue;
    Cluster& k = clusters[cluster_of_group[r]];
    recentre(from.vox, k);
    first[cluster_of_group[r]] = fit_alone(from, k.voxels, axis(clusters, k));
  }
}

// Where branches leave at a narrow angle, the layers below their separation hold them in one
// cluster, whose section sits between them. From the tips down, each fork's cluster is split
// among its children, each voxel going to the child nearest over the graph. Parts whose
// fitted centres are apart become clusters of their own and the fork moves down a layer;
// parts closer than that stay one cluster (a single stem cut in halves fits the same circle
// twice, which ends the descent at the true fork). A part for a tip or a tip's fragment (less
// than two layers above it), or a part too small to fit, stays with the nearest part.
void split_merged(Slices& s, const PointSource& from, const Graph& graph, const Bridges& bridges,
                  double spacing, std::vector<Section>& first) {
  const std::vector<std::uint32_t> order = breadth_first(s);
  std::vector<std::uint32_t> slot(from.vox.centers.size(), kNone);
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const std::uint32_t c = *it;
    if (c == s.root || s.clusters[c].children.size() < 2) continue;
    const std::vector<std::uint32_t> kids = s.clusters[c].children;
    const std::vector<std::uint32_t> voxels = s.clusters[c].voxels;
    for (std::size_t i = 0; i < voxels.size(); ++i) slot[voxels[i]] = static_cast<std::uint32_t>(i);
    const std::vector<std::size_t> label = nearest_child(s, graph, bridges, c, kids, voxels, slot);
    std::vector<std::vector<std::uint32_t>> part(kids.size());
    for (std::size_t i = 0; i < voxels.size(); ++i)
      if (label[i] < kids.size()) part[label[i]].push_back(voxels[i]);
    UnionFind together = group_parts(s, from, first, c, kids, part, spacing);
    std::size_t groups = 0;
    for (std::uint32_t g = 0; g < kids.size(); ++g) groups += together.find(g) == g;
    if (groups < 2) continue;
    split_cluster(s, from, first, c, kids, voxels, label, part, together);
  }
}

// The section of each cluster of `order`: a cylinder through it and its parent and child
// where the branch is unbranched, else its first fit.
std::vector<Section> cylinder_sections(const Slices& s, const PointSource& from,
                                       const std::vector<std::uint32_t>& order,
                                       const std::vector<Section>& first, unsigned threads) {
  std::vector<Section> sections(order.size());
  core::parallel_chunks(order.size(), threads, [&](std::size_t b, std::size_t e) {
    std::vector<Vec> pts;
    for (std::size_t k = b; k < e; ++k) {
      const Cluster& c = s.clusters[order[k]];
      if (c.children.size() != 1 || c.parent == kNone ||
          s.clusters[c.parent].children.size() != 1) {
        sections[k] = first[order[k]];
        continue;
      }
      pts.clear();
      points_of(from, c.voxels, pts);
      points_of(from, s.clusters[c.parent].voxels, pts);
      points_of(from, s.clusters[c.children.front()].voxels, pts);
      const Vec a = first[c.children.front()].center - first[c.parent].center;
      sections[k] = a.norm() > 0 ? fit_cylinder(pts, a.normalized(), first[order[k]].center)
                                 : first[order[k]];
    }
  });
  return sections;
}

}  // namespace

FineSkeleton fit_sections(Slices& slices, const PointSource& from, const Graph& graph,
                          const Bridges& bridges, double spacing, unsigned threads) {
  std::vector<Section> first(slices.clusters.size());
  {
    const std::vector<std::uint32_t> order = breadth_first(slices);
    core::parallel_chunks(order.size(), threads, [&](std::size_t b, std::size_t e) {
      for (std::size_t k = b; k < e; ++k) {
        const Cluster& c = slices.clusters[order[k]];
        first[order[k]] = fit_alone(from, c.voxels, axis(slices.clusters, c));
      }
    });
  }
  merge_arcs(slices, from, first);
  split_merged(slices, from, graph, bridges, spacing, first);
  const std::vector<std::uint32_t> order = breadth_first(slices);
  std::vector<std::uint32_t> index(slices.clusters.size(), kNone);
  for (std::size_t k = 0; k < order.size(); ++k) index[order[k]] = static_cast<std::uint32_t>(k);
  const std::vector<Section> sections = cylinder_sections(slices, from, order, first, threads);
  FineSkeleton out;
  out.tree.skeleton.resize(order.size());
  out.area_ratio.assign(order.size(), 1);
  for (std::size_t k = 0; k < order.size(); ++k) {
    const Cluster& c = slices.clusters[order[k]];
    core::SkeletonNode& node = out.tree.skeleton[k];
    node.position = sections[k].center;
    node.radius = sections[k].radius;
    if (sections[k].closed && sections[k].radius > 0)
      out.area_ratio[k] = sections[k].area_radius / sections[k].radius;
    node.id = static_cast<std::int64_t>(k);
    node.parent = c.parent == kNone ? -1 : static_cast<std::int64_t>(index[c.parent]);
    out.closed += sections[k].closed;
  }
  out.sections = sections.size();
  return out;
}

}  // namespace lsys::extract
