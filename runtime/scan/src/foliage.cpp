// Leaf clutter for scans: the grammar's own leaves, none, or synthetic leaves around twigs.
#include <cmath>
#include <numbers>

#include "lsys/core/random.hpp"
#include "lsys/scan/scan.hpp"
#include "lsys/turtle/turtle.hpp"

namespace lsys::scan {

geom::Geometry with_foliage(const geom::Geometry& g, const FoliageOptions& o) {
  geom::Geometry out = g;
  if (o.mode == Foliage::None) out.polygons.clear();
  if (o.mode != Foliage::Synthetic) return out;
  const geom::Color green = turtle::palette(2);  // the turtle's leaf colour
  for (std::size_t i = 0; i < g.segments.size(); ++i) {
    const geom::Segment& s = g.segments[i];
    if (s.radius > o.twig_radius) continue;
    // The draws of segment i: a stream of its own, keyed by the seed and its index.
    core::CounterStream r(o.seed, 0xf0, i);
    std::uint64_t k = 0;
    for (int leaf = 0; leaf < o.leaves_per_twig; ++leaf) {
      const double t = r.uniform(k++);
      const double around = 2 * std::numbers::pi * r.uniform(k++);
      const double tilt = (r.uniform(k++) - 0.5) * std::numbers::pi / 2;
      const geom::Frame& f = s.frame_start;
      const geom::Vec3 base = s.start + (s.end - s.start) * t;
      // A leaf points away from the twig at `around`, tilted along the twig by `tilt`.
      const geom::Vec3 out_dir = f.left * std::cos(around) + f.up * std::sin(around);
      const geom::Vec3 axis = (out_dir * std::cos(tilt) + f.heading * std::sin(tilt)).normalized();
      const geom::Vec3 side = axis.cross(f.heading).normalized() * (o.leaf_size * 0.25);
      const geom::Vec3 tip = base + axis * o.leaf_size;
      const geom::Vec3 mid = base + axis * (o.leaf_size * 0.5);
      out.polygons.push_back({{base, mid + side, tip, mid - side}, green});
    }
  }
  return out;
}

}  // namespace lsys::scan
