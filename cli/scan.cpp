// lsys scan: a virtual laser scan of a derived tree and its true skeleton.
#include "scan.hpp"

#include <iostream>
#include <memory>
#include <utility>

#include <fmt/format.h>

#include "commands.hpp"
#include "lsys/turtle/skeleton.hpp"

namespace lsys::cli {
namespace {

std::function<int()> add_flags(CLI::App& app) {
  auto c = std::make_shared<ScanCommand>();
  app.add_option("file", c->file, "The .lsys file (or cpfg's .l file)")->required();
  app.add_option("-o,--output", c->output,
                 "CLOUD.ply (binary: float x y z, uchar station, uchar leaf) or CLOUD.xyz "
                 "(x y z station leaf); leaf is 1 where the ray first hit a leaf, 0 wood")
      ->required();
  app.add_option("--truth", c->truth, "SKELETON.csv: node_id,parent_id,x,y,z,radius")->required();
  app.add_option("--max-points", c->options.max_points,
                 fmt::format("Stop with an error when the cloud would pass N points (default "
                             "{}, sized to this machine's memory)",
                             scan::default_max_points()))
      ->check(CLI::PositiveNumber);
  app.add_option("--stations", c->options.stations, "Scanner stations around the tree")
      ->check(CLI::Range(1, 255));
  app.add_option("--distance", c->options.distance,
                 "Radius of the stations' circle (default: from the tree's size)");
  app.add_option("--angular-step", c->options.angular_step_deg, "Degrees between rays")
      ->check(CLI::PositiveNumber);
  app.add_option("--noise", c->options.noise_sigma, "Gaussian range noise, sigma")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--dropout", c->options.dropout, "Probability that a return is lost")
      ->check(CLI::Range(0.0, 1.0));
  app.add_flag("--mixed-pixels", c->options.mixed_pixels, "Mixed-pixel points at silhouettes");
  add_choice<scan::Foliage>(app, "--foliage", c->foliage.mode,
                            {{"grammar", scan::Foliage::Grammar},
                             {"none", scan::Foliage::None},
                             {"synthetic", scan::Foliage::Synthetic}},
                            "Leaf clutter: grammar (its own leaves, default), none, or "
                            "synthetic leaves around twigs; its points are labelled leaf");
  app.add_option("--leaf-size", c->foliage.leaf_size, "Length of synthetic leaves")
      ->check(CLI::PositiveNumber);
  app.add_option("--twig-radius", c->foliage.twig_radius,
                 "Synthetic leaves grow on segments thinner than this radius")
      ->check(CLI::PositiveNumber);
  add_geometry(app, c->geometry);
  return [c] { return run_scan(*c); };
}

}  // namespace

int run_scan(const ScanCommand& c) {
  std::string ext = lower_extension(c.output);
  if (ext != ".ply" && ext != ".xyz")
    throw UsageError(fmt::format("-o {}: the cloud is a .ply or .xyz file", c.output));
  if (lower_extension(c.truth) != ".csv")
    throw UsageError(fmt::format("--truth {}: the skeleton is a .csv file", c.truth));
  check_output("-o", c.output, {c.file});
  check_output("--truth", c.truth, {c.file});
  Compilation comp;
  if (auto status = compile(c.file, c.geometry.compile_options(), comp)) return *status;
  write_scan(scan_tree(*comp.program, c), c);
  return kOk;
}

Scanned scan_tree(const ir::Program& p, const ScanCommand& c) {
  geom::Geometry g = geometry_of(p, c.geometry.beside(c.output), p.derivation_length);
  scan::FoliageOptions f = c.foliage;
  f.seed = p.seed;
  // Leaves are the polygons (the grammar's or synthetic); segments and spheres are wood.
  geom::Geometry wood = scan::with_foliage(g, f), leaves;
  leaves.polygons = std::move(wood.polygons);
  wood.polygons.clear();
  const mesh::Options m = mesh_options(c.geometry);
  scan::ScanOptions o = c.options;
  o.seed = p.seed;  // --seed drives the derivation and the scanner's noise alike
  return {scan::scan(mesh::build(wood, m), mesh::build(leaves, m), o), turtle::skeleton_of(g)};
}

void write_scan(const Scanned& s, const ScanCommand& c) {
  try {
    Outputs out;
    out.write(c.output, [&] { scan::write_cloud(s.cloud, c.output); });
    out.write(c.truth, [&] { scan::write_truth_csv(s.truth, c.truth); });
    out.keep();
  } catch (const std::runtime_error& e) {
    throw IoError(e.what());
  }
  std::cerr << fmt::format(
      "{}: {} points from {} stations ({} rays in {:.2f} s); {}: the true "
      "skeleton\n",
      c.output, s.cloud.xyz.size() / 3, c.options.stations, s.cloud.stats.rays,
      s.cloud.stats.seconds, c.truth);
}

Command make_scan() {
  return {"scan",
          "Scan a derived tree with a virtual laser scanner; write the cloud and true skeleton",
          add_flags};
}

}  // namespace lsys::cli
