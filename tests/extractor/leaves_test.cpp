// Wood and leaves apart, against the virtual scanner's labels: Honda's tree (bench/trees)
// scanned bare and with synthetic leaves on its twigs.
#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "lsys/compiler/compile.hpp"
#include "lsys/extractor/reconstruct.hpp"
#include "lsys/grow/grow.hpp"
#include "lsys/mesh/mesh.hpp"
#include "lsys/scan/scan.hpp"

namespace {

using namespace lsys;

struct Scanned {
  scan::Cloud cloud;
  extract::Reconstruction r;
};

Scanned scan_and_extract(bool with_leaves, extract::Leaves mode) {
  Compilation c = compile_file(std::string(LSYS_SOURCE_DIR) + "/bench/trees/honda.lsys");
  REQUIRE(c.program);
  grow::Options g;
  g.derive.steps = c.program->derivation_length;
  g.derive.seed = c.program->seed;
  const geom::Geometry grown = grow::grow(*c.program, g).geometry;
  geom::Geometry wood = grown, leaves;
  wood.polygons.clear();
  scan::FoliageOptions f;
  f.mode = scan::Foliage::Synthetic;
  if (with_leaves) leaves.polygons = scan::with_foliage(grown, f).polygons;
  scan::ScanOptions o;
  o.noise_sigma = 0.002;
  o.angular_step_deg = 0.06;
  Scanned s;
  s.cloud = scan::scan(mesh::build(wood), mesh::build(leaves), o);
  core::PointCloud cloud;
  for (std::size_t i = 0; i < s.cloud.size(); ++i)
    cloud.points.emplace_back(s.cloud.xyz[3 * i], s.cloud.xyz[3 * i + 1], s.cloud.xyz[3 * i + 2]);
  extract::ReconstructOptions ro;
  ro.skeleton.leaves = mode;
  s.r = extract::reconstruct(cloud, ro);
  return s;
}

}  // namespace

TEST_CASE("separate_leaves: a bare tree keeps its wood, a leafy one loses mostly leaves") {
  const Scanned bare = scan_and_extract(false, extract::Leaves::Auto);
  CHECK(!bare.r.stats.leaves_removed);
  CHECK(bare.r.tree.leaves.empty());
  CHECK(bare.r.stats.leaf_fraction < 0.05);

  const Scanned leafy = scan_and_extract(true, extract::Leaves::Auto);
  REQUIRE(leafy.r.stats.leaves_removed);
  const std::vector<std::uint8_t>& label = leafy.cloud.leaf;
  const auto leaves = static_cast<double>(std::count(label.begin(), label.end(), 1));
  double hit = 0;
  for (const std::uint32_t i : leafy.r.tree.leaves) hit += label[i];
  const double removed = static_cast<double>(leafy.r.tree.leaves.size());
  MESSAGE("leaf share ", leaves / static_cast<double>(label.size()), ", precision ", hit / removed,
          ", recall ", hit / leaves, ", wood lost ",
          (removed - hit) / (static_cast<double>(label.size()) - leaves));
  CHECK(hit / removed > 0.7);
  CHECK(hit / leaves > 0.3);
  CHECK((removed - hit) / (static_cast<double>(label.size()) - leaves) < 0.1);
  // No point is both wood and leaf.
  std::vector<char> is_leaf(label.size(), 0);
  for (const std::uint32_t i : leafy.r.tree.leaves) is_leaf[i] = 1;
  CHECK(std::none_of(leafy.r.tree.points.begin(), leafy.r.tree.points.end(),
                     [&](std::uint32_t i) { return is_leaf[i] != 0; }));

  // Keep measures every point as wood; the volume with the leaves removed is nearer the bare
  // tree's.
  const Scanned kept = scan_and_extract(true, extract::Leaves::Keep);
  CHECK(kept.r.tree.leaves.empty());
  const double v0 = bare.r.measurements.volume_total;
  CHECK(std::abs(leafy.r.measurements.volume_total - v0) <
        std::abs(kept.r.measurements.volume_total - v0));
}
