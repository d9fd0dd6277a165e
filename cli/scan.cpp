// lsys scan: a virtual laser scan of a derived tree and its true skeleton.
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "lsys/scan/scan.hpp"

namespace lsys::cli {

int run_scan(const ScanCommand& c) {
  std::string ext = lower_extension(c.output);
  if (ext != ".ply" && ext != ".xyz")
    throw UsageError(fmt::format("-o {}: the cloud is a .ply or .xyz file", c.output));
  if (lower_extension(c.truth) != ".csv")
    throw UsageError(fmt::format("--truth {}: the skeleton is a .csv file", c.truth));
  check_output("-o", c.output, {c.file});
  check_output("--truth", c.truth, {c.file});
  Compilation comp;
  if (auto status = compile(c.file, c.geometry.derive.compile_options(), comp)) return *status;
  const ir::Program& p = *comp.program;
  geom::Geometry g = geometry_of(p, c.geometry, p.derivation_length);
  scan::FoliageOptions f = c.foliage;
  f.seed = p.seed;
  mesh::Mesh m = mesh::build(scan::with_foliage(g, f), mesh_options(c.geometry));
  scan::ScanOptions o = c.options;
  o.seed = p.seed;  // --seed drives the derivation and the scanner's noise alike
  scan::Cloud cloud = scan::scan(m, o);
  try {
    Outputs out;
    out.write(c.output, [&] { scan::write_cloud(cloud, c.output); });
    out.write(c.truth, [&] { scan::write_truth_csv(scan::truth_skeleton(g), c.truth); });
    out.keep();
  } catch (const std::runtime_error& e) {
    throw IoError(e.what());
  }
  std::cerr << fmt::format(
      "{}: {} points from {} stations ({} rays in {:.2f} s); {}: the true "
      "skeleton\n",
      c.output, cloud.xyz.size() / 3, c.options.stations, cloud.stats.rays, cloud.stats.seconds,
      c.truth);
  return kOk;
}

}  // namespace lsys::cli
