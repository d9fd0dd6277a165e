// The skeletonizer's graph: the cloud downsampled to voxels and the point spacing
// (voxelize.cpp), the neighbourhood graph over the voxels (its edges weighed along thick
// stems' axes) and shortest-path distances over it (graph.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>
#include <numeric>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "lsys/core/point_cloud.hpp"

namespace lsys::extract {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

struct UnionFind {
  std::vector<std::uint32_t> parent;
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

// The downsampled cloud: one point per occupied voxel (the centroid of its points), with the
// original points of each voxel (order[first[v] .. first[v + 1]]).
struct Voxels {
  std::vector<Eigen::Vector3d> centers;
  std::vector<Eigen::Vector3d> cells;  // the voxel's lattice position (index times size)
  std::vector<std::uint32_t> first, order;
};

// The cloud downsampled to voxels of `size`.
Voxels voxelize(const core::PointCloud& cloud, double size, unsigned threads);

// The median distance from a point to its nearest neighbour, estimated on a subsample of
// at most 100 000 points and scaled back to the whole cloud as for a surface.
double point_spacing(const core::PointCloud& cloud);

// The neighbourhood graph (CSR) of the voxel centers: every pair within radius r, and for
// points with fewer than 4 such neighbours (thin twigs, far from the scanner) their 4
// nearest within `reach`, both ways. Edges weigh the distance between the voxels'
// lattice positions, not their centroids: shortest paths along a stem then run straight, so
// that layers of equal distance are rings around it, not helices broken into arcs.
struct Graph {
  std::vector<std::uint32_t> begin, to;
  std::vector<float> weight;
  std::size_t degree(std::size_t i) const { return begin[i + 1] - begin[i]; }
};

Graph neighbourhood(const Voxels& v, double r, double reach, unsigned threads);

// On a stem thicker than the graph's reach, the voxels around a voxel lie on a patch of its
// surface, and the stem's axis is the direction most nearly perpendicular to the patch
// normals around it. An edge between two such voxels with the same axis weighs its length
// as if the stem were shrunk across its axis five times: shortest paths then climb the stem
// instead of winding around it where the scan leaves gaps (a whorl's limbs shade the stem
// above them), so that layers of equal distance are rings across the stem, not helices.
// Thin branches, whose neighbourhoods are lines, keep their lengths.
void follow_axes(Graph& g, const Voxels& v, unsigned threads);

// Shortest-path distances over the graph (plus extra bridge edges) from `sources`, which
// start at `start` each.
std::vector<double> dijkstra(
    const Graph& g, const std::vector<std::vector<std::pair<std::uint32_t, double>>>& bridges,
    const std::vector<std::pair<std::uint32_t, double>>& sources, const std::vector<char>& removed);

}  // namespace lsys::extract
