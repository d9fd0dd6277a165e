// The skeletonizer: voxel downsampling → neighbourhood graph → noise removal (isolated points
// and fragments that no short gap joins to the tree) → ground removal → root (the largest
// cluster of the lowest layer) → distance from the root (geodesic over the graph, along thick
// stems' axes, or height) → layers → clusters per layer (cross-sections) → a tree over the
// clusters, with gaps that cut a thick branch bridged → fitted sections, with arcs of one stem
// joined and the sections of arms merged above their fork split among them → pruning of
// spurious twigs, fork placement, smoothing and straightened tips → radii bounded by the
// tree's own allometry. Before the layers, leaves are told from wood (leaves.cpp) and, when
// detected, left out. The stages are in stages.hpp, one a file.
#include "lsys/extractor/skeletonize.hpp"

#include <algorithm>
#include <thread>

#include <fmt/format.h>

#include "stages.hpp"

namespace lsys::extract {
namespace {

// Fewer points than this hold no tree: not even a stem's cross-section and its axis.
constexpr std::size_t kMinPoints = 10;

// The graph's reach for sparse voxels (thin twigs, far from the scanner): 1.5 layers, so that
// a twig's points a layer apart are joined.
constexpr double kSparseReachLayers = 1.5;

// A radius the cloud resolves: twice the points' scatter about the thick branches' surface.
// Thinner, the section's width is the noise's (a twig of any radius below it fits about as
// wide).
constexpr double kResolvedScatters = 2;

// Layers, their clusters and the clusters' tree, from the distances of `r`.
Slices slice(const Voxels& vox, const Graph& graph, const Reach& r, const Plane& ground,
             double interval, Slicing slicing, const std::vector<char>& removed) {
  Slices s = cluster_layers(vox, graph, r, ground, interval, slicing, removed);
  link_clusters(s);
  return s;
}

}  // namespace

Tree skeletonize(const core::PointCloud& cloud, const Options& options, Stats* stats) {
  Stats local;
  Stats& st = stats ? *stats : local;
  st = Stats{};
  const unsigned threads =
      options.threads ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  auto progress = [&](const std::string& stage, double f) {
    if (options.progress) options.progress(stage, f);
  };
  st.points = cloud.points.size();
  if (cloud.points.size() < kMinPoints)
    throw core::CloudError(fmt::format("{} point{} too few to extract a tree from",
                                       cloud.points.size(),
                                       cloud.points.size() == 1 ? " is" : "s are"));
  const Scales scales = choose_scales(cloud, options);
  st.spacing = scales.spacing, st.interval = scales.interval, st.voxel = scales.voxel;
  progress("downsampling", 0.05);
  const Voxels vox = voxelize(cloud, scales.voxel, threads);
  progress("neighbourhood graph", 0.15);
  Graph graph = neighbourhood(vox, scales.radius, scales.interval * kSparseReachLayers, threads);
  if (options.slicing == Slicing::Geodesic) follow_axes(graph, vox, threads);
  std::vector<char> removed = isolated(graph);
  const Plane ground = remove_ground(vox, scales.interval, scales.voxel, removed);
  progress("distances", 0.3);
  Reach r = distances(vox, graph, ground, scales.interval, options.slicing, removed);
  const LeafSplit leaves =
      separate_leaves(cloud, vox, graph, r, scales.interval, options.leaves, removed);
  if (leaves.removed) reach(vox, graph, scales.interval, r, removed);
  st.leaf_fraction = leaves.fraction, st.leaves_removed = leaves.removed;
  progress("layers", 0.5);
  Slices slices = slice(vox, graph, r, ground, scales.interval, options.slicing, removed);
  const auto points = [&](const Slices& s) {
    return PointSource{cloud, vox, s.level, s.layer, scales.interval, scales.thickness};
  };
  // A bridge across a gap changes the distances beyond it: the second pass.
  if (bridge_gaps(slices, points(slices), scales, r)) {
    reach(vox, graph, scales.interval, r, removed);
    slices = slice(vox, graph, r, ground, scales.interval, options.slicing, removed);
  }
  st.layers = layer_count(slices);
  const PointCounts counts = count_points(vox, removed);
  st.kept = counts.kept, st.noise = counts.noise, st.ground = counts.ground;
  st.leaves = leaves.removed ? counts.leaves : leaves.points;
  progress("cross-sections", 0.7);
  FineSkeleton fine =
      fit_sections(slices, points(slices), graph, r.bridges, scales.spacing, threads);
  st.sections = fine.sections, st.closed = fine.closed;
  progress("pruning", 0.9);
  fine.tree.points = points_marked(vox, removed, kKept);
  fine.tree.leaves = points_marked(vox, removed, kLeaf);
  const Refined refined = refine_skeleton(fine.tree.skeleton, std::move(fine.area_ratio), ground,
                                          r.zmin, scales, cloud, fine.tree.points, threads);
  st.pruned = refined.pruned;
  st.scatter = refined.scatter;
  st.taper = correct_radii(fine.tree.skeleton, kMeasuredSpacings * scales.spacing,
                           kResolvedScatters * refined.scatter);
  progress("done", 1.0);
  return std::move(fine.tree);
}

}  // namespace lsys::extract
