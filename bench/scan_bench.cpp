// Virtual-scan throughput: ABOP Fig. 2.8a (examples/fig2-08-ternary.lsys) derived to n = 7,
// read by the turtle with width_scale 2 and meshed as tubes (109 k triangles; n = 8 gives
// 328 k), scanned from 3 stations at 0.05 degrees.
//
// Usage: scan_bench [STEPS] [THREADS] [ANGULAR_STEP_DEG]
// Prints the mesh size, the rays, the points, the tracing time and rays/s in total and per
// thread (the best of 3 scans).
#include <algorithm>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <fmt/format.h>

#include "lsys/compiler/compile.hpp"
#include "lsys/derive/derive.hpp"
#include "lsys/grow/grow.hpp"
#include "lsys/mesh/mesh.hpp"
#include "lsys/scan/scan.hpp"
#include "lsys/turtle/turtle.hpp"

int main(int argc, char** argv) {
  const auto steps = static_cast<std::uint32_t>(argc > 1 ? std::atoi(argv[1]) : 7);
  const auto threads = static_cast<unsigned>(argc > 2 ? std::atoi(argv[2]) : 0);
  const double step = argc > 3 ? std::atof(argv[3]) : 0.05;

  lsys::Compilation c =
      lsys::compile_file(std::string(LSYS_EXAMPLES_DIR) + "/fig2-08-ternary.lsys");
  if (!c.program) throw std::runtime_error("fig2-08-ternary.lsys does not compile");
  lsys::grow::Options d;
  d.derive.steps = steps;
  d.turtle.width_scale = 2;
  const lsys::geom::Geometry g = lsys::grow::grow(*c.program, d).geometry;
  const lsys::mesh::Mesh m = lsys::mesh::build(g);
  fmt::print("mesh: n={} segments={} triangles={} vertices={}\n", steps, g.segments.size(),
             m.triangle_count(), m.vertex_count());

  lsys::scan::ScanOptions o;
  o.stations = 3;
  o.angular_step_deg = step;
  o.threads = threads;
  lsys::scan::Cloud best;
  for (int run = 0; run < 3; ++run) {
    lsys::scan::Cloud cloud = lsys::scan::scan(m, o);
    if (run == 0 || cloud.stats.seconds < best.stats.seconds) best = std::move(cloud);
  }
  const double rate = static_cast<double>(best.stats.rays) / best.stats.seconds;
  fmt::print("scan: stations=3 step={} deg threads={} rays={} points={} ({:.1f}% hits)\n", step,
             best.stats.threads, best.stats.rays, best.size(),
             100.0 * static_cast<double>(best.size()) / static_cast<double>(best.stats.rays));
  fmt::print("time: {:.3f} s  {:.2f} M rays/s  {:.2f} M rays/s per thread\n", best.stats.seconds,
             rate / 1e6, rate / 1e6 / best.stats.threads);
}
