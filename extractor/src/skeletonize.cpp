// The skeletonizer: voxel downsampling → neighbourhood graph → noise removal (isolated points
// and fragments that no short gap joins to the tree) → root (the largest cluster of the
// lowest layer) → distance from the root (geodesic over the graph, along thick stems' axes,
// or height) → layers → clusters per layer (cross-sections) → a tree over the clusters, with
// gaps that cut a thick branch bridged → fitted sections, with arcs of one stem joined and
// the sections of arms merged above their fork split among them → pruning of spurious
// twigs, fork placement, smoothing and straightened tips.
#include "lsys/extractor/skeletonize.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <queue>
#include <tuple>
#include <thread>
#include <unordered_map>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "graph.hpp"
#include "grid.hpp"
#include "refine.hpp"
#include "section.hpp"

namespace lsys::extract {
namespace {

using Vec = Eigen::Vector3d;
constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

struct Cluster {
  int layer = 0;
  std::vector<std::uint32_t> voxels;
  Vec centroid = Vec::Zero();
  std::uint32_t parent = kNone;
  std::vector<std::uint32_t> children;
};

class Skeletonizer {
 public:
  Skeletonizer(const core::PointCloud& cloud, const Options& o, Stats& st)
      : cloud_(cloud), o_(o), st_(st),
        threads_(o.threads ? o.threads : std::max(1u, std::thread::hardware_concurrency())) {}

  Tree run() {
    st_.points = cloud_.points.size();
    if (cloud_.points.size() < 10)
      throw core::CloudError(fmt::format("{} point{} too few to extract a tree from",
                                   cloud_.points.size(),
                                   cloud_.points.size() == 1 ? " is" : "s are"));
    choose_scales();
    progress("downsampling", 0.05);
    vox_ = voxelize(cloud_, st_.voxel, threads_);
    progress("neighbourhood graph", 0.15);
    graph_ = neighbourhood(vox_, radius_, st_.interval * 1.5, threads_);
    if (o_.slicing == Slicing::Geodesic) follow_axes(graph_, vox_, threads_);
    removed_.assign(vox_.centers.size(), 0);
    for (std::size_t i = 0; i < vox_.centers.size(); ++i) removed_[i] = graph_.degree(i) < 2;
    remove_ground();
    progress("distances", 0.3);
    distances();
    progress("layers", 0.5);
    cluster_layers();
    link_clusters();
    if (join_gaps()) {
      reach();
      cluster_layers();
      link_clusters();
    }
    count_points();
    progress("cross-sections", 0.7);
    Tree tree = fit_sections();
    progress("pruning", 0.9);
    postprocess(tree);
    progress("done", 1.0);
    return tree;
  }

 private:
  void progress(const std::string& stage, double f) const {
    if (o_.progress) o_.progress(stage, f);
  }

  void choose_scales() {
    Eigen::Vector3f lo = cloud_.points[0], hi = lo;
    for (const auto& p : cloud_.points) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
    const double height = hi.z() - lo.z(), size = (hi - lo).cast<double>().norm();
    if (!(size > 0)) throw core::CloudError("all points are at the same position");
    spacing_ = st_.spacing = point_spacing(cloud_);
    st_.interval = o_.interval > 0 ? o_.interval
                                   : std::max(5 * spacing_, std::max(height, size / 2) / 300);
    st_.voxel = o_.voxel > 0 ? o_.voxel : std::max(st_.interval / 4, spacing_ / 2);
    radius_ = std::max(2 * st_.voxel, 2.5 * spacing_);
    radius_ = std::min(radius_, std::max(st_.interval, 2 * st_.voxel));
    thickness_ = o_.thickness > 0 ? std::min(o_.thickness, st_.interval) : st_.interval;
  }

  double weight(std::uint32_t v) const { return vox_.first[v + 1] - vox_.first[v]; }

  // Calls f(neighbour, weight) for every graph and bridge edge of voxel v.
  template <class F>
  void each_edge(std::uint32_t v, F&& f) const {
    for (std::uint32_t k = graph_.begin[v]; k < graph_.begin[v + 1]; ++k) f(graph_.to[k], graph_.weight[k]);
    for (auto [j, w] : bridges_[v]) f(j, w);
  }

  // A cluster's centroid: its voxels' centres weighted by their point counts.
  void recentre(Cluster& c) const {
    c.centroid = Vec::Zero();
    double w = 0;
    for (std::uint32_t v : c.voxels) c.centroid += weight(v) * vox_.centers[v], w += weight(v);
    c.centroid /= w;
  }

  // The root: the largest connected cluster of the lowest layer. Then distances from it,
  // joining fragments across gaps of up to a few layers (occlusion), nearest first.
  void distances() {
    const std::size_t n = vox_.centers.size();
    double zmin = kInf;
    for (std::size_t i = 0; i < n; ++i)
      if (!removed_[i]) zmin = std::min(zmin, up(vox_.centers[i]));
    if (zmin == kInf && std::find(removed_.begin(), removed_.end(), kGround) != removed_.end())
      throw core::CloudError("the cloud is only ground: no stem stands on it");
    if (zmin == kInf) throw core::CloudError("no point has a neighbour: the cloud is only noise");
    zmin_ = zmin;
    UnionFind base(n);
    auto in_base = [&](std::size_t i) {
      return !removed_[i] && up(vox_.centers[i]) < zmin + st_.interval;
    };
    for (std::uint32_t i = 0; i < n; ++i)
      if (in_base(i))
        for (std::uint32_t k = graph_.begin[i]; k < graph_.begin[i + 1]; ++k)
          if (in_base(graph_.to[k])) base.unite(i, graph_.to[k]);
    std::vector<double> mass(n, 0);
    std::uint32_t root = kNone;
    for (std::uint32_t i = 0; i < n; ++i)
      if (in_base(i)) {
        const std::uint32_t r = base.find(i);
        mass[r] += weight(i);
        if (root == kNone || mass[r] > mass[root]) root = r;
      }
    sources_.clear();
    for (std::uint32_t i = 0; i < n; ++i)
      if (in_base(i) && base.find(i) == root)
        sources_.emplace_back(i, o_.slicing == Slicing::Height ? 0.0 : up(vox_.centers[i]) - zmin);
    bridges_.assign(n, {});
    reach();
  }

  // The widest scan gap (occlusion) bridged: 4 layers.
  double max_gap() const { return 4 * st_.interval; }

  // The voxels reached so far: their centres (for a grid) and indices.
  struct Reached {
    std::vector<Vec> centers;
    std::vector<std::uint32_t> ids;
  };
  Reached reached_voxels() const {
    Reached r;
    for (std::uint32_t i = 0; i < vox_.centers.size(); ++i)
      if (dist_[i] < kInf) r.centers.push_back(vox_.centers[i]), r.ids.push_back(i);
    return r;
  }

  // Distances from the sources over the graph and bridges; each fragment not reached gets a
  // bridge from its voxel nearest a reached one, up to 4 layers away, and so on. Voxels no
  // bridge reaches are removed as noise.
  void reach() {
    const std::size_t n = vox_.centers.size();
    const double gap = max_gap();
    for (int round = 0; round < 16; ++round) {
      dist_ = dijkstra(graph_, bridges_, sources_, removed_);
      const Reached reached = reached_voxels();
      const Grid grid(reached.centers, gap);
      // The nearest reached voxel of every unreached fragment.
      UnionFind frag(n);
      for (std::uint32_t i = 0; i < n; ++i)
        if (!removed_[i] && dist_[i] == kInf)
          for (std::uint32_t k = graph_.begin[i]; k < graph_.begin[i + 1]; ++k)
            if (!removed_[graph_.to[k]]) frag.unite(i, graph_.to[k]);
      std::vector<std::tuple<double, std::uint32_t, std::uint32_t>> best(n, {kInf, 0, 0});
      for (std::uint32_t i = 0; i < n; ++i) {
        if (removed_[i] || dist_[i] < kInf) continue;
        auto& b = best[frag.find(i)];
        grid.within(vox_.centers[i], gap, [&](std::uint32_t j, double d2) {
          if (d2 < std::get<0>(b)) b = {d2, i, reached.ids[j]};
        });
      }
      bool joined = false;
      for (const auto& [d2, from, to] : best)
        if (d2 < kInf) {
          const double d = std::sqrt(d2);
          bridges_[from].emplace_back(to, d);
          bridges_[to].emplace_back(from, d);
          joined = true;
        }
      if (!joined) break;
    }
    for (std::size_t i = 0; i < n; ++i)
      if (dist_[i] == kInf && !removed_[i]) removed_[i] = 1;
  }

  // The points kept, those dropped as ground, and those dropped as noise (isolated, or in
  // fragments no bridge reaches).
  void count_points() {
    const std::size_t n = vox_.centers.size();
    for (std::size_t i = 0; i < n; ++i) {
      const auto w = static_cast<std::size_t>(weight(static_cast<std::uint32_t>(i)));
      (removed_[i] == kGround ? st_.ground : removed_[i] ? st_.noise : st_.kept) += w;
    }
  }

  void remove_ground();

  // A scan's gap (occlusion) can cut a branch: its part beyond the gap is then reached through
  // whatever touches it (a neighbour's twigs), backwards from its far end, and the near part
  // ends in a tip as thick as the branch, which no branch does. Such a tip (its parent's or
  // grandparent's section at least two spacings in radius: the tip's own is often a few
  // points) whose axis points, across up to 4 layers and within 30 degrees, at a voxel reached
  // by a route at least a layer longer than across the gap, and reached from ahead (its
  // cluster's parent lies beyond it, within 45 degrees of the axis), gets a bridge to the
  // nearest such voxel. Returns whether it made one.
  bool join_gaps() {
    const double gap = max_gap();
    const Reached reached = reached_voxels();
    const Grid grid(reached.centers, gap);
    bool joined = false;
    for (const Cluster& c : clusters_) {
      if (!c.children.empty() || c.parent == kNone) continue;
      const std::uint32_t up = clusters_[c.parent].parent;
      if (up == kNone) continue;
      const Vec to_tip = c.centroid - clusters_[up].centroid;
      if (!(to_tip.norm() > 0)) continue;
      const Vec a = to_tip.normalized();
      if (std::max(fit_alone(clusters_[c.parent].voxels, a).radius,
                   fit_alone(clusters_[up].voxels, a).radius) < 2 * spacing_)
        continue;
      std::uint32_t u = c.voxels.front();
      for (std::uint32_t v : c.voxels)
        if (dist_[v] > dist_[u]) u = v;
      double best = kInf;
      std::uint32_t to = kNone;
      grid.within(vox_.centers[u], gap, [&](std::uint32_t j, double d2) {
        const std::uint32_t v = reached.ids[j];
        const Vec d = vox_.centers[v] - vox_.centers[u];
        const double l = std::sqrt(d2);
        if (!(l < best) || d.dot(a) < std::cos(std::numbers::pi / 6) * l ||
            !(dist_[v] > dist_[u] + l + st_.interval))
          return;
        const Cluster& t = clusters_[cluster_of_[v]];
        if (t.parent == kNone) return;
        const Vec front = t.centroid - clusters_[t.parent].centroid;
        if (front.dot(a) < -std::cos(std::numbers::pi / 4) * front.norm()) best = l, to = v;
      });
      if (to == kNone) continue;
      bridges_[u].emplace_back(to, best);
      bridges_[to].emplace_back(u, best);
      joined = true;
    }
    return joined;
  }

  // The height of p above the plane z = a x + b y + c, given as (a, b, c).
  static double above(const Vec& plane, const Vec& p) {
    return p.z() - plane.dot(Vec(p.x(), p.y(), 1));
  }

  // The height above the ground (above z = 0 where no ground was found).
  double up(const Vec& p) const { return above(ground_, p); }

  double level(std::uint32_t i) const {
    return o_.slicing == Slicing::Height ? up(vox_.centers[i]) - zmin_ : dist_[i];
  }

  // Clusters: connected parts of each layer (graph and bridge edges within the layer).
  void cluster_layers() {
    const std::size_t n = vox_.centers.size();
    clusters_.clear();
    layer_.assign(n, -1);
    for (std::size_t i = 0; i < n; ++i)
      if (!removed_[i])
        layer_[i] = static_cast<int>(std::floor(level(static_cast<std::uint32_t>(i)) / st_.interval));
    UnionFind uf(n);
    for (std::uint32_t i = 0; i < n; ++i)
      if (layer_[i] >= 0)
        each_edge(i, [&](std::uint32_t j, double) {
          if (layer_[j] == layer_[i]) uf.unite(i, j);
        });
    cluster_of_.assign(n, kNone);
    for (std::uint32_t i = 0; i < n; ++i) {
      if (layer_[i] < 0) continue;
      const std::uint32_t r = uf.find(i);
      if (cluster_of_[r] == kNone) {
        cluster_of_[r] = static_cast<std::uint32_t>(clusters_.size());
        clusters_.push_back({layer_[i], {}, Vec::Zero(), kNone, {}});
      }
      cluster_of_[i] = cluster_of_[r];
      clusters_[cluster_of_[i]].voxels.push_back(i);
    }
    for (auto& c : clusters_) recentre(c);
    int layers = 0;
    for (const auto& c : clusters_) layers = std::max(layers, c.layer + 1);
    st_.layers = static_cast<std::size_t>(layers);
    // Edges between clusters, for linking.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> pairs;
    for (std::uint32_t i = 0; i < n; ++i)
      if (layer_[i] >= 0)
        each_edge(i, [&](std::uint32_t j, double) {
          if (layer_[j] >= 0 && cluster_of_[j] != cluster_of_[i])
            pairs.emplace_back(cluster_of_[i], cluster_of_[j]);
        });
    std::sort(pairs.begin(), pairs.end());
    pairs.erase(std::unique(pairs.begin(), pairs.end()), pairs.end());
    adjacent_.assign(clusters_.size(), {});
    for (auto [a, b] : pairs) adjacent_[a].push_back(b);
  }

  // A tree over the clusters: shortest paths between centroids from the root's cluster.
  void link_clusters() {
    root_cluster_ = kNone;
    double best = kInf;
    for (std::uint32_t c = 0; c < clusters_.size(); ++c)
      for (std::uint32_t v : clusters_[c].voxels)
        if (level(v) < best) best = level(v), root_cluster_ = c;
    std::vector<double> d(clusters_.size(), kInf);
    using Item = std::pair<double, std::uint32_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    d[root_cluster_] = 0;
    queue.emplace(0, root_cluster_);
    while (!queue.empty()) {
      const auto [dc, c] = queue.top();
      queue.pop();
      if (dc > d[c]) continue;
      for (std::uint32_t a : adjacent_[c]) {
        const double nd = dc + (clusters_[a].centroid - clusters_[c].centroid).norm();
        if (nd < d[a]) d[a] = nd, clusters_[a].parent = c, queue.emplace(nd, a);
      }
    }
    for (std::uint32_t c = 0; c < clusters_.size(); ++c)
      if (clusters_[c].parent != kNone) clusters_[clusters_[c].parent].children.push_back(c);
  }

  // The unit axis at cluster c: from its parent's centroid to its children's mean.
  Vec axis(const Cluster& c) const {
    Vec from = c.parent != kNone ? clusters_[c.parent].centroid : c.centroid;
    Vec to = c.centroid;
    if (!c.children.empty()) {
      to = Vec::Zero();
      for (std::uint32_t k : c.children) to += clusters_[k].centroid;
      to /= static_cast<double>(c.children.size());
    }
    Vec a = to - from;
    return a.norm() > 0 ? a.normalized() : Vec::UnitZ();
  }

  // The points of cluster c (at most 4096, evenly strided; the slab part for height slicing).
  void points_of(const Cluster& c, std::vector<Vec>& pts) const { points_of(c.voxels, pts); }

  void points_of(const std::vector<std::uint32_t>& voxels, std::vector<Vec>& pts) const {
    std::size_t total = 0;
    for (std::uint32_t v : voxels) total += vox_.first[v + 1] - vox_.first[v];
    const std::size_t stride = std::max<std::size_t>(1, total / 4096);
    std::size_t seen = 0;
    for (std::uint32_t v : voxels)
      for (std::uint32_t q = vox_.first[v]; q < vox_.first[v + 1]; ++q, ++seen)
        if (seen % stride == 0 && in_slab(v))
          pts.push_back(cloud_.points[vox_.order[q]].cast<double>());
  }

  // The clusters reached from the root: root first, breadth first.
  std::vector<std::uint32_t> breadth_first() const {
    std::vector<std::uint32_t> order{root_cluster_};
    for (std::size_t k = 0; k < order.size(); ++k)
      for (std::uint32_t c : clusters_[order[k]].children) order.push_back(c);
    return order;
  }

  Section fit_alone(const std::vector<std::uint32_t>& voxels, const Vec& axis) const {
    std::vector<Vec> pts;
    points_of(voxels, pts);
    if (pts.size() < 3)
      for (std::uint32_t v : voxels) pts.push_back(vox_.centers[v]);
    return fit_section(pts, axis);
  }

  void merge_arcs(std::vector<Section>& first);
  void split_merged(std::vector<Section>& first);

  // Every cluster reached from the root becomes a skeleton node (breadth first) at its
  // fitted section. A first fit of each cluster alone gives the axes (and the parts of merged
  // sections, split_merged); the second fits a least-squares cylinder to each cluster with its
  // parent and child where the branch is unbranched (three layers), starting from the axis
  // through the first fits' centers.
  Tree fit_sections() {
    std::vector<Section> first(clusters_.size());
    {
      const std::vector<std::uint32_t> order = breadth_first();
      core::parallel_chunks(order.size(), threads_, [&](std::size_t b, std::size_t e) {
        for (std::size_t k = b; k < e; ++k)
          first[order[k]] = fit_alone(clusters_[order[k]].voxels, axis(clusters_[order[k]]));
      });
    }
    merge_arcs(first);
    split_merged(first);
    const std::vector<std::uint32_t> order = breadth_first();
    std::vector<std::uint32_t> index(clusters_.size(), kNone);
    for (std::size_t k = 0; k < order.size(); ++k) index[order[k]] = static_cast<std::uint32_t>(k);
    std::vector<Section> sections(order.size());
    core::parallel_chunks(order.size(), threads_, [&](std::size_t b, std::size_t e) {
      std::vector<Vec> pts;
      for (std::size_t k = b; k < e; ++k) {
        const Cluster& c = clusters_[order[k]];
        if (c.children.size() != 1 || c.parent == kNone ||
            clusters_[c.parent].children.size() != 1) {
          sections[k] = first[order[k]];
          continue;
        }
        pts.clear();
        points_of(c, pts);
        points_of(clusters_[c.parent], pts);
        points_of(clusters_[c.children.front()], pts);
        const Vec a = first[c.children.front()].center - first[c.parent].center;
        sections[k] = a.norm() > 0 ? fit_cylinder(pts, a.normalized(), first[order[k]].center)
                                   : first[order[k]];
      }
    });
    Tree tree;
    tree.skeleton.resize(order.size());
    for (std::size_t k = 0; k < order.size(); ++k) {
      const Cluster& c = clusters_[order[k]];
      SkeletonNode& node = tree.skeleton[k];
      node.position = sections[k].center;
      node.radius = sections[k].radius;
      node.parent = c.parent == kNone ? -1 : static_cast<std::ptrdiff_t>(index[c.parent]);
      node.slice = c.layer;
      st_.closed += sections[k].closed;
    }
    st_.sections = sections.size();
    return tree;
  }

  bool in_slab(std::uint32_t v) const {
    return level(v) - layer_[v] * st_.interval <= thickness_;
  }

  void postprocess(Tree& tree);

  const core::PointCloud& cloud_;
  const Options& o_;
  Stats& st_;
  unsigned threads_;
  double spacing_ = 0, radius_ = 0, thickness_ = 0, zmin_ = 0;  // zmin_: of up()
  Vec ground_ = Vec::Zero();  // the ground plane z = a x + b y + c as (a, b, c)
  Voxels vox_;
  Graph graph_;
  static constexpr char kGround = 2;  // removed_: the voxel is ground (else 1: noise)
  std::vector<char> removed_;
  std::vector<std::vector<std::pair<std::uint32_t, double>>> bridges_;
  std::vector<std::pair<std::uint32_t, double>> sources_;
  std::vector<double> dist_;
  std::vector<int> layer_;
  std::vector<std::uint32_t> cluster_of_;
  std::vector<Cluster> clusters_;
  std::vector<std::vector<std::uint32_t>> adjacent_;
  std::uint32_t root_cluster_ = kNone;
};

// Where a stem's layer comes apart into arcs (a sparse or shaded scan, a whorl), the arcs are
// sibling clusters; left apart, each would start a chain through part of the stem, side by
// side. From the root up, a cluster whose voxels lie (70% of them) on the ring of a larger
// sibling's fitted circle (0.5 to 1.25 radii from its axis) joins that sibling.
void Skeletonizer::merge_arcs(std::vector<Section>& first) {
  std::vector<std::uint32_t> queue{root_cluster_};
  for (std::size_t q = 0; q < queue.size(); ++q) {
    const std::uint32_t c = queue[q];
    std::vector<std::uint32_t> kids = clusters_[c].children;
    std::stable_sort(kids.begin(), kids.end(), [&](std::uint32_t a, std::uint32_t b) {
      return clusters_[a].voxels.size() > clusters_[b].voxels.size();
    });
    std::vector<std::uint32_t> grown;
    // Across the stem's axis at c: an arc's own axis leans towards its side.
    const Vec a = axis(clusters_[c]);
    std::vector<Section> rings(kids.size());
    for (std::size_t g = 1; g < kids.size(); ++g) {
      Cluster& from = clusters_[kids[g]];
      for (std::size_t h = 0; h < g; ++h) {
        Cluster& into = clusters_[kids[h]];
        if (into.voxels.empty() || into.layer != from.layer) continue;
        if (!rings[h].fitted) rings[h] = fit_alone(into.voxels, a);
        const Section& ring = rings[h];
        if (!ring.fitted) continue;
        std::size_t on = 0;
        for (std::uint32_t v : from.voxels) {
          const Vec d = vox_.centers[v] - ring.center;
          const double across = (d - d.dot(a) * a).norm();
          on += across > 0.5 * ring.radius && across < 1.25 * ring.radius;
        }
        if (10 * on < 7 * from.voxels.size()) continue;
        for (std::uint32_t v : from.voxels) cluster_of_[v] = kids[h], into.voxels.push_back(v);
        for (std::uint32_t k : from.children) clusters_[k].parent = kids[h], into.children.push_back(k);
        from.voxels.clear();
        from.children.clear();
        std::erase(clusters_[c].children, kids[g]);
        grown.push_back(kids[h]);
        rings[h] = fit_alone(into.voxels, a);
        break;
      }
    }
    std::sort(grown.begin(), grown.end());
    grown.erase(std::unique(grown.begin(), grown.end()), grown.end());
    for (std::uint32_t g : grown) {
      Cluster& k = clusters_[g];
      recentre(k);
      first[g] = fit_alone(k.voxels, axis(k));
    }
    for (std::uint32_t k : clusters_[c].children) queue.push_back(k);
  }
}

// Where branches leave at a narrow angle, the layers below their separation hold them in one
// cluster, whose section sits between them. From the tips down, each fork's cluster is split
// among its children, each voxel going to the child nearest over the graph. Parts whose
// fitted centres are apart (by 1.15 times the larger radius, so that neither centre lies in
// the other branch, and 2 spacings) become clusters of their own and the fork moves down a
// layer; parts closer than that stay one cluster (a single stem cut in halves fits the same
// circle twice, which ends the descent at the true fork). A part for a tip or a tip's
// fragment (less than two layers above it), or a part too small to fit, stays with the
// nearest part.
void Skeletonizer::split_merged(std::vector<Section>& first) {
  const std::vector<std::uint32_t> order = breadth_first();
  std::vector<std::uint32_t> slot(vox_.centers.size(), kNone);
  // A branch, not a tip's fragment: at least two layers go on from it.
  auto branch = [&](std::uint32_t k) {
    return std::any_of(clusters_[k].children.begin(), clusters_[k].children.end(),
                       [&](std::uint32_t g) { return !clusters_[g].children.empty(); });
  };
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const std::uint32_t c = *it;
    if (c == root_cluster_ || clusters_[c].children.size() < 2) continue;
    const std::vector<std::uint32_t> kids = clusters_[c].children;
    const std::vector<std::uint32_t> voxels = clusters_[c].voxels;
    for (std::size_t i = 0; i < voxels.size(); ++i) slot[voxels[i]] = static_cast<std::uint32_t>(i);
    // Each voxel's nearest child over the graph, from the voxels that touch a child.
    std::vector<double> d(voxels.size(), kInf);
    std::vector<std::size_t> label(voxels.size(), kids.size());
    using Item = std::tuple<double, std::uint32_t, std::size_t>;
    std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
    for (std::uint32_t i = 0; i < voxels.size(); ++i)
      each_edge(voxels[i], [&](std::uint32_t j, double w) {
        const auto k = std::find(kids.begin(), kids.end(), cluster_of_[j]) - kids.begin();
        if (k < static_cast<std::ptrdiff_t>(kids.size())) queue.emplace(w, i, static_cast<std::size_t>(k));
      });
    while (!queue.empty()) {
      const auto [di, i, k] = queue.top();
      queue.pop();
      if (di >= d[i]) continue;
      d[i] = di, label[i] = k;
      each_edge(voxels[i], [&, at = di, kid = k](std::uint32_t j, double w) {
        if (cluster_of_[j] == c && at + w < d[slot[j]]) queue.emplace(at + w, slot[j], kid);
      });
    }
    std::vector<std::vector<std::uint32_t>> part(kids.size());
    for (std::size_t i = 0; i < voxels.size(); ++i)
      if (label[i] < kids.size()) part[label[i]].push_back(voxels[i]);
    const Vec from = clusters_[clusters_[c].parent].centroid;
    std::vector<Section> fit(kids.size());
    std::vector<char> usable(kids.size(), 0);
    for (std::size_t k = 0; k < kids.size(); ++k) {
      if (part[k].size() < 3 || !branch(kids[k])) continue;
      const Vec a = first[kids[k]].center - from;
      fit[k] = fit_alone(part[k], a.norm() > 0 ? a.normalized() : axis(clusters_[c]));
      usable[k] = fit[k].fitted && fit[k].radius < 1.5 * first[kids[k]].radius + 2 * spacing_;
    }
    UnionFind together(kids.size());
    for (std::size_t g = 0; g < kids.size(); ++g)
      for (std::size_t h = g + 1; h < kids.size(); ++h)
        if (usable[g] && usable[h] &&
            (fit[g].center - fit[h].center).norm() <
                std::max(1.15 * std::max(fit[g].radius, fit[h].radius), 2 * spacing_))
          together.unite(static_cast<std::uint32_t>(g), static_cast<std::uint32_t>(h));
    for (std::size_t g = 0; g < kids.size(); ++g) {
      if (usable[g]) continue;
      std::size_t best = kids.size();
      double near = kInf;
      for (std::size_t h = 0; h < kids.size(); ++h) {
        const double dist = (first[kids[h]].center - first[kids[g]].center).norm();
        if (usable[h] && dist < near) near = dist, best = h;
      }
      together.unite(static_cast<std::uint32_t>(g), static_cast<std::uint32_t>(best < kids.size() ? best : 0));
    }
    std::size_t groups = 0;
    for (std::uint32_t g = 0; g < kids.size(); ++g) groups += together.find(g) == g;
    if (groups < 2) continue;
    // One cluster per group of parts; the group of the first part keeps c's index.
    std::vector<std::uint32_t> cluster_of_group(kids.size(), kNone);
    cluster_of_group[together.find(0)] = c;
    const std::uint32_t parent = clusters_[c].parent;
    for (std::uint32_t g = 0; g < kids.size(); ++g) {
      if (together.find(g) != g || g == together.find(0)) continue;
      cluster_of_group[g] = static_cast<std::uint32_t>(clusters_.size());
      clusters_.push_back({clusters_[c].layer, {}, Vec::Zero(), parent, {}});
      clusters_[parent].children.push_back(cluster_of_group[g]);
      first.emplace_back();
    }
    for (std::size_t g = 0; g < kids.size(); ++g) {
      const std::uint32_t to = cluster_of_group[together.find(static_cast<std::uint32_t>(g))];
      if (to != c) std::erase(clusters_[c].children, kids[g]);
      clusters_[kids[g]].parent = to;
      if (to != c) clusters_[to].children.push_back(kids[g]);
    }
    clusters_[c].voxels.clear();
    for (std::size_t g = 0; g < kids.size(); ++g) {
      const std::uint32_t to = cluster_of_group[together.find(static_cast<std::uint32_t>(g))];
      for (std::uint32_t v : part[g]) cluster_of_[v] = to, clusters_[to].voxels.push_back(v);
    }
    for (std::uint32_t i = 0; i < voxels.size(); ++i)
      if (label[i] == kids.size()) clusters_[c].voxels.push_back(voxels[i]);  // unreached
    for (std::size_t g = 0; g < kids.size(); ++g) {
      const std::uint32_t r = together.find(static_cast<std::uint32_t>(g));
      if (r != g) continue;
      Cluster& k = clusters_[cluster_of_group[r]];
      recentre(k);
      first[cluster_of_group[r]] = fit_alone(k.voxels, axis(k));
    }
  }
}

// A scan of a standing tree often holds the ground around its foot: left in, the lowest layer
// is a patch of ground metres wide, the root a cross-section of it, and the stem grows out of
// the ground's far side. The lowest voxels (one layer) spread like the ground when their
// horizontal extent (twice the larger principal deviation in x, y: a disc's radius) reaches a
// tenth of the cloud's height, where a stem's foot is a few hundredths. Then a plane is
// fitted to the lowest voxel of each column (cells of 4 voxels; those within a tenth of the
// height of the lowest point): least squares over the columns within `tol` of the last
// plane, from the horizontal one through the lowest point and a tenth of the height, ten
// times, each time with `tol` 3 robust deviations (1.4826 median absolute residuals) of the
// columns it kept, at least 2 voxels. If that plane is near level (within 30 degrees), every
// voxel less than 2 `tol` above it is ground (the columns' lowest voxels lie below the
// ground's middle), and heights are measured from it from then on: the root is the stem's
// lowest cross-section above the ground, where a slope leaves the cloud's lowest point far
// from the foot.
void Skeletonizer::remove_ground() {
  const std::size_t n = vox_.centers.size();
  double z0 = kInf, top = -kInf;
  for (std::size_t i = 0; i < n; ++i)
    if (!removed_[i])
      z0 = std::min(z0, vox_.centers[i].z()), top = std::max(top, vox_.centers[i].z());
  if (z0 == kInf) return;
  const double height = top - z0;
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  std::vector<Eigen::Vector2d> base;
  for (std::size_t i = 0; i < n; ++i)
    if (!removed_[i] && vox_.centers[i].z() < z0 + st_.interval)
      base.push_back(vox_.centers[i].head<2>()), mean += base.back();
  if (base.size() < 3) return;
  mean /= static_cast<double>(base.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& p : base) cov += (p - mean) * (p - mean).transpose();
  cov /= static_cast<double>(base.size());
  if (2 * std::sqrt(std::max(0.0, cov.eigenvalues().real().maxCoeff())) < 0.1 * height) return;
  std::unordered_map<std::uint64_t, Vec> lowest;  // by column of 4 by 4 voxels
  for (std::size_t i = 0; i < n; ++i) {
    const Vec& c = vox_.centers[i];
    if (removed_[i] || c.z() >= z0 + 0.1 * height) continue;
    const Eigen::Vector3i column =
        (vox_.cells[i] / st_.voxel).array().round().cast<int>() / 4 * Eigen::Array3i(1, 1, 0);
    auto [it, added] = lowest.try_emplace(Grid::key(column), c);
    if (!added && c.z() < it->second.z()) it->second = c;
  }
  Vec plane(0, 0, z0);
  double tol = 0.1 * height;
  std::vector<double> deviations;
  for (int it = 0; it < 10; ++it) {
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    std::size_t used = 0;
    for (const auto& entry : lowest) {
      const Vec& c = entry.second;
      if (std::abs(above(plane, c)) >= tol) continue;
      const Vec row(c.x(), c.y(), 1);
      A += row * row.transpose(), b += row * c.z(), ++used;
    }
    if (used < 3) return;
    const Eigen::Vector3d next = A.ldlt().solve(b);
    if (!next.allFinite()) return;
    plane = next;
    deviations.clear();
    for (const auto& entry : lowest)
      if (const double r = above(plane, entry.second); std::abs(r) < tol)
        deviations.push_back(std::abs(r));
    if (deviations.empty()) return;
    tol = std::max(3 * 1.4826 * median(deviations), 2 * st_.voxel);
  }
  if (Vec(-plane.x(), -plane.y(), 1).normalized().z() < std::cos(std::numbers::pi / 6)) return;
  ground_ = plane;
  for (std::size_t i = 0; i < n; ++i)
    if (!removed_[i] && above(plane, vox_.centers[i]) < 2 * tol) removed_[i] = kGround;
}

void Skeletonizer::postprocess(Tree& tree) {
  auto& s = tree.skeleton;
  // The root goes down its axis to the lowest point of the stem.
  if (s.size() > 1) {
    const auto kids = child_lists(s);
    const Vec a = (s[kids[0].empty() ? 0 : kids[0].front()].position - s[0].position).normalized();
    if (a.z() > 0.3) s[0].position -= a * ((up(s[0].position) - zmin_) / a.z());
  }
  st_.pruned = prune_twigs(s, 0.8 * st_.interval);
  place_forks(s, 4, 2 * st_.interval);
  smooth(s, 3, 4 * spacing_);
  straighten_tips(s, 4);
  std::vector<std::uint32_t> kept;
  for (std::size_t v = 0; v < vox_.centers.size(); ++v)
    if (!removed_[v])
      kept.insert(kept.end(), vox_.order.begin() + vox_.first[v],
                  vox_.order.begin() + vox_.first[v + 1]);
  refit_stretches(s, cloud_.points, kept, {4 * spacing_, spacing_, 2.5 * st_.interval}, threads_);
}

}  // namespace

Tree skeletonize(const core::PointCloud& cloud, const Options& options, Stats* stats) {
  Stats local;
  Stats& st = stats ? *stats : local;
  st = Stats{};
  return Skeletonizer(cloud, options, st).run();
}

}  // namespace lsys::extract
