// The skeletonizer's stages (skeletonize.cpp calls them in this order) and the plain data they
// hand on. Each stage is a free function, one a file: what it reads is in its parameters, what
// it makes in its result or in a parameter it names as an output.
//
//   choose_scales      voxelize.cpp   the cloud → spacing, layer interval, voxel size
//   voxelize           voxelize.cpp   the cloud → voxels (graph.hpp)
//   neighbourhood      graph.cpp      voxels → the neighbourhood graph (graph.hpp)
//   follow_axes        graph.cpp      geodesic slicing: edges along thick stems reweighed
//   isolated           denoise.cpp    the graph → voxels removed as isolated noise
//   remove_ground      ground.cpp     voxels → the ground plane; its voxels removed
//   distances          distances.cpp  voxels kept → the root and the distances from it (and
//                                     reach, denoise.cpp: fragments bridged or removed)
//   cluster_layers     layers.cpp     distances → layers and their clusters
//   link_clusters      link.cpp       clusters → the clusters' tree
//   bridge_gaps        link.cpp       the tree's thick tips → bridges across occlusions; if
//                                     any, reach, cluster_layers and link_clusters again
//   separate_leaves    leaves.cpp     wood and leaves apart; if leaves are removed, reach
//                                     again without them
//   count_points       denoise.cpp    the points kept and removed, for the report
//   fit_sections       sections.cpp   clusters → the fine skeleton at their fitted sections
//   refine_skeleton    refine.cpp     the fine skeleton pruned, its forks placed, smoothed,
//                                     stretches refitted (stretches.cpp)
//   correct_radii      taper.cpp      radii bounded by the tree's fitted allometry
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "graph.hpp"
#include "lsys/core/point_cloud.hpp"
#include "lsys/extractor/skeletonize.hpp"
#include "lsys/extractor/tree.hpp"
#include "section.hpp"

namespace lsys::extract {

inline constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();

// Why a voxel is left out (`removed`, one entry a voxel): kept, noise or ground.
inline constexpr char kKept = 0;
inline constexpr char kNoise = 1;
inline constexpr char kGround = 2;
inline constexpr char kLeaf = 3;

// The scales the stages work at, from the cloud and the options.
struct Scales {
  double spacing = 0;    // median distance between neighbouring points
  double interval = 0;   // layer interval
  double voxel = 0;      // downsampling voxel
  double radius = 0;     // the neighbourhood graph's radius
  double thickness = 0;  // height slicing: the thickness of a layer's slab
};

// Throws core::CloudError when all points are at the same position.
Scales choose_scales(const core::PointCloud& cloud, const Options& o);

// The point count of voxel v.
inline double weight(const Voxels& vox, std::uint32_t v) {
  return vox.first[v + 1] - vox.first[v];
}

// Voxels with fewer than two neighbours: isolated points, noise (kNoise); the others kKept.
std::vector<char> isolated(const Graph& graph);

// The ground plane z = a x + b y + c as (a, b, c); zero where no ground was found.
using Plane = Eigen::Vector3d;

// The height of p above `plane`.
inline double above(const Plane& plane, const Eigen::Vector3d& p) {
  return p.z() - plane.dot(Eigen::Vector3d(p.x(), p.y(), 1));
}

// The ground around the tree's foot, when the lowest layer spreads like one: its voxels are
// marked kGround in `removed`. Returns its plane (zero when there is none).
Plane remove_ground(const Voxels& vox, double interval, double voxel, std::vector<char>& removed);

// Extra edges that join fragments across gaps of the scan, both ways: (voxel, length).
using Bridges = std::vector<std::vector<std::pair<std::uint32_t, double>>>;

// Calls f(neighbour, weight) for every graph and bridge edge of voxel v.
template <class F>
void each_edge(const Graph& graph, const Bridges& bridges, std::uint32_t v, F&& f) {
  for (std::uint32_t k = graph.begin[v]; k < graph.begin[v + 1]; ++k)
    f(graph.to[k], graph.weight[k]);
  for (auto [j, w] : bridges[v]) f(j, w);
}

// Distances from the root: the sources (the root's voxels, each with its start), the bridges
// made so far, and every voxel's distance over graph and bridges (kInf: not reached).
struct Reach {
  double zmin = 0;  // the lowest kept voxel's height above the ground
  std::vector<std::pair<std::uint32_t, double>> sources;
  Bridges bridges;
  std::vector<double> dist;
};

// The root (the largest connected cluster of the lowest layer) and the distances from it.
// Throws core::CloudError when no voxel is kept.
Reach distances(const Voxels& vox, const Graph& graph, const Plane& ground, double interval,
                Slicing slicing, std::vector<char>& removed);

// Wood and leaves apart (leaves.cpp): the voxels classified as leaves are marked kLeaf in
// `removed` when `mode` is Remove, or Auto and they hold enough of the points.
struct LeafSplit {
  std::size_t voxels = 0, points = 0;  // classified as leaves
  double fraction = 0;                 // of the points reached
  bool removed = false;
};
LeafSplit separate_leaves(const core::PointCloud& cloud, const Voxels& vox, const Graph& graph,
                          const Reach& r, double interval, Leaves mode, std::vector<char>& removed);

// The widest scan gap (occlusion) bridged, in layers.
inline constexpr double kMaxGapLayers = 4;

// Distances over the graph and `r.bridges` from `r.sources` into `r.dist`; each fragment not
// reached gets a bridge (into `r.bridges`) from its voxel nearest a reached one, up to
// kMaxGapLayers away, and so on. Voxels no bridge reaches are marked kNoise in `removed`.
void reach(const Voxels& vox, const Graph& graph, double interval, Reach& r,
           std::vector<char>& removed);

// The voxels reached so far: their centres (for a grid) and indices.
struct Reached {
  std::vector<Eigen::Vector3d> centers;
  std::vector<std::uint32_t> ids;
};
Reached reached_voxels(const Voxels& vox, const std::vector<double>& dist);

// The points kept, those dropped as ground, and those dropped as noise.
struct PointCounts {
  std::size_t kept = 0, noise = 0, ground = 0, leaves = 0;
};
PointCounts count_points(const Voxels& vox, const std::vector<char>& removed);

// A connected part of one layer (a cross-section), a node of the clusters' tree.
struct Cluster {
  int layer = 0;
  std::vector<std::uint32_t> voxels;
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  std::uint32_t parent = kNone;
  std::vector<std::uint32_t> children;
};

// The layers and their clusters, linked into a tree from the root's cluster.
struct Slices {
  std::vector<double> level;  // every voxel's distance from the root (or height above it)
  std::vector<int> layer;     // every voxel's layer; -1: removed
  std::vector<std::uint32_t> cluster_of;
  std::vector<Cluster> clusters;
  std::vector<std::vector<std::uint32_t>> adjacent;  // clusters joined by an edge
  std::uint32_t root = kNone;                        // the root's cluster
};

// Layers of `interval` across the distances (or heights) and their clusters: connected parts,
// over graph and bridge edges within a layer. Not yet linked (link_clusters).
Slices cluster_layers(const Voxels& vox, const Graph& graph, const Reach& r, const Plane& ground,
                      double interval, Slicing slicing, const std::vector<char>& removed);

// The clusters' tree (into their parents and children): shortest paths between centroids
// from the root's cluster (into `s.root`), the one that holds the lowest level.
void link_clusters(Slices& s);

// The number of layers that hold a cluster.
std::size_t layer_count(const Slices& s);

// Where a cluster's points come from: the cloud's points of its voxels, those in their
// layer's slab (`thickness` thick at the bottom of each layer).
struct PointSource {
  const core::PointCloud& cloud;
  const Voxels& vox;
  const std::vector<double>& level;  // Slices::level
  const std::vector<int>& layer;     // Slices::layer
  double interval = 0, thickness = 0;
};

// A cluster's centroid: its voxels' centres weighted by their point counts.
void recentre(const Voxels& vox, Cluster& c);

// Appends the points of `voxels` (at most a few thousand, evenly strided) to `pts`.
void points_of(const PointSource& from, const std::vector<std::uint32_t>& voxels,
               std::vector<Eigen::Vector3d>& pts);

// The section fitted to the points of `voxels` (their centres when too few) across `axis`.
Section fit_alone(const PointSource& from, const std::vector<std::uint32_t>& voxels,
                  const Eigen::Vector3d& axis);

// Bridges (into `r.bridges`) across gaps that cut a thick branch (see link.cpp). Returns
// whether it made one: distances and slices must then be made again.
bool bridge_gaps(const Slices& s, const PointSource& from, const Scales& scales, Reach& r);

// The fine skeleton: a node per cluster reached from the root, at its fitted section, and
// how many sections were fitted, how many of them closed contours.
struct FineSkeleton {
  Tree tree;
  // Each node's area radius over its radius (1 but for closed contours; see section.hpp).
  std::vector<double> area_ratio;
  std::size_t sections = 0, closed = 0;
};

// The clusters of `slices` are regrouped on the way: arcs of one stem joined, the clusters of
// arms merged below their fork split among them.
FineSkeleton fit_sections(Slices& slices, const PointSource& from, const Graph& graph,
                          const Bridges& bridges, double spacing, unsigned threads);

// The points of the voxels whose `removed` entry is `mark` (kKept: the tree's), voxel by
// voxel.
std::vector<std::uint32_t> points_marked(const Voxels& vox, const std::vector<char>& removed,
                                         char mark);

// The fine skeleton refined: the root taken down its axis to the stem's lowest point
// (`zmin` above `ground`), spurious twigs pruned, forks placed, smoothed, tips straightened
// and stretches refitted to the `kept` points of `cloud`: the twigs pruned and the scan's
// noise about the thick branches (refit_stretches).
struct Refined {
  std::size_t pruned = 0;
  double scatter = 0;
};
// The radii are the sections' perimeter radii until the twigs are pruned, then take their
// area radii (`area_ratio`, one a node).
Refined refine_skeleton(std::vector<core::SkeletonNode>& s, std::vector<double> area_ratio,
                        const Plane& ground, double zmin, const Scales& scales,
                        const core::PointCloud& cloud, const std::vector<std::uint32_t>& kept,
                        unsigned threads);

// Radii measured from 4 spacings: a section with points enough that noise does not inflate
// it.
inline constexpr double kMeasuredSpacings = 4;

// Every radius bounded by the tree's own radius model, fitted to the nodes of radius at least
// `measured`; the nodes thinner than `resolved` are the ones the cloud cannot resolve
// (taper.cpp).
Taper correct_radii(std::vector<core::SkeletonNode>& s, double measured, double resolved);

}  // namespace lsys::extract
