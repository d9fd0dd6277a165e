// Distances from the root. The root is the largest connected cluster of the lowest layer
// (by point count: the stem's foot, not a tuft of grass beside it); its voxels are the
// sources, each starting at its height above the lowest voxel (geodesic slicing: the root's
// layer is then cut level) or at 0 (height slicing, which does not use the distances but
// their reach). The distances run over the graph and the bridges that reach() makes across
// the gaps of the scan.
#include <algorithm>

#include "stages.hpp"

namespace lsys::extract {

Reach distances(const Voxels& vox, const Graph& graph, const Plane& ground, double interval,
                Slicing slicing, std::vector<char>& removed) {
  const std::size_t n = vox.centers.size();
  double zmin = kInf;
  for (std::size_t i = 0; i < n; ++i)
    if (!removed[i]) zmin = std::min(zmin, above(ground, vox.centers[i]));
  if (zmin == kInf && std::find(removed.begin(), removed.end(), kGround) != removed.end())
    throw core::CloudError("the cloud is only ground: no stem stands on it");
  if (zmin == kInf) throw core::CloudError("no point has a neighbour: the cloud is only noise");
  Reach r;
  r.zmin = zmin;
  UnionFind base(n);
  auto in_base = [&](std::size_t i) {
    return !removed[i] && above(ground, vox.centers[i]) < zmin + interval;
  };
  for (std::uint32_t i = 0; i < n; ++i)
    if (in_base(i))
      for (std::uint32_t k = graph.begin[i]; k < graph.begin[i + 1]; ++k)
        if (in_base(graph.to[k])) base.unite(i, graph.to[k]);
  std::vector<double> mass(n, 0);
  std::uint32_t root = kNone;
  for (std::uint32_t i = 0; i < n; ++i)
    if (in_base(i)) {
      const std::uint32_t b = base.find(i);
      mass[b] += weight(vox, i);
      if (root == kNone || mass[b] > mass[root]) root = b;
    }
  for (std::uint32_t i = 0; i < n; ++i)
    if (in_base(i) && base.find(i) == root)
      r.sources.emplace_back(
          i, slicing == Slicing::Height ? 0.0 : above(ground, vox.centers[i]) - zmin);
  r.bridges.assign(n, {});
  reach(vox, graph, interval, r, removed);
  return r;
}

}  // namespace lsys::extract
