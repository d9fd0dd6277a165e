// The `lsys` command: flags of each subcommand and the mapping of errors to exit statuses
// (0 success, 2 bad usage, 65 invalid input, 74 unreadable or unwritable file, 70 internal).
#include <filesystem>
#include <iostream>
#include <map>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "lsys/core/error.hpp"
#include "lsys/core/point_cloud.hpp"
#include "lsys/mesh/mesh.hpp"
#include "lsys/scan/scan.hpp"

using namespace lsys::cli;

namespace {

void add_geometry(CLI::App& app, GeometryArgs& g) {
  g.derive.add_to(app);
  CLI::Option* frustums =
      app.add_flag("--frustums", g.frustums, "One truncated cone per segment, as the paper does");
  app.add_flag("--tubes", g.tubes, "Generalized cylinders along each unbranched chain (default)")
      ->excludes(frustums);
  app.add_option("--tube-sides", g.tube_sides, "Vertices around a branch")
      ->check(CLI::Range(3, 64));
  app.add_option("--width-scale", g.width_scale, "Multiply every '!' width by S")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-triangles", g.max_triangles,
                 fmt::format("Stop with an error when the mesh would pass N triangles (default "
                             "{}, sized to this machine's memory)",
                             lsys::mesh::default_max_triangles()))
      ->check(CLI::PositiveNumber);
}

// An option taking one of `choices` (in any case) into an enum; anything else is an error
// that lists them.
template <class E>
CLI::Option* add_choice(CLI::App& app, const std::string& name, E& target,
                        std::vector<std::pair<std::string, E>> choices, const std::string& help) {
  std::string names;
  for (const auto& choice : choices) names += (names.empty() ? "" : "|") + choice.first;
  auto set = [&target, choices, name, names](const std::string& text) {
    for (const auto& [choice, value] : choices)
      if (CLI::detail::to_lower(text) == choice) {
        target = value;
        return;
      }
    throw CLI::ValidationError(name, fmt::format("'{}' is not one of {}", text, names));
  };
  return app.add_option_function<std::string>(name, set, help)->type_name(names);
}

// The values of --up (extract, render).
std::vector<std::pair<std::string, lsys::core::Up>> up_axes() {
  return {{"z", lsys::core::Up::Z}, {"y", lsys::core::Up::Y}, {"x", lsys::core::Up::X}};
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lsys: a compiler and runtime for parametric L-systems"};
  app.footer(kExitStatus);
  app.require_subcommand(1);
  app.set_version_flag("--version", "lsys 0.1.0");

  DeriveCommand d;
  CLI::App* derive = app.add_subcommand("derive", "Derive a .lsys file and print the string");
  derive->add_option("file", d.file, "The .lsys file")->required();
  d.derive.add_to(*derive);
  derive->add_option("--format", d.format, "Output format")->check(CLI::IsMember({"text", "json"}));
  derive->add_flag(
      "--stats", d.stats,
      "Print one JSON line {modules, steps, seconds, peak_bytes} instead of the string");
  derive->add_flag("--interpret", d.interpret,
                   "Apply the interpretation rules to the derived string before printing it");
  derive->footer(kExitStatus);

  std::vector<std::string> check_files;
  CLI::App* check = app.add_subcommand("check", "Check .lsys files and print diagnostics only");
  check->add_option("files", check_files, "The .lsys files")->required();
  check->footer(kExitStatus);

  std::string fmt_file;
  bool in_place = false, check_format = false;
  CLI::App* format = app.add_subcommand("fmt", "Print a .lsys file in canonical form");
  format->add_option("file", fmt_file, "The .lsys file")->required();
  format->add_flag("-i,--in-place", in_place, "Rewrite the file instead of printing it");
  format->add_flag("--check", check_format,
                   "Print nothing; exit 1 when the file is not in canonical form");
  format->footer(kExitStatus);

  MeshCommand m;
  CLI::App* mesh = app.add_subcommand("mesh", "Derive a .lsys file and write its mesh");
  mesh->add_option("file", m.file, "The .lsys file")->required();
  mesh->add_option("-o,--output", m.output, "OUT.obj, .ply, .stl, .glb or .gltf")->required();
  add_geometry(*mesh, m.geometry);
  mesh->footer(kExitStatus);

  RenderCommand r;
  CLI::App* render = app.add_subcommand(
      "render",
      "Render a .lsys file or a point cloud (.xyz .txt .csv .asc .pts .ptx .ply .las) to PNG; two inputs side by side");
  render->add_option("inputs", r.inputs, "One or two .lsys files or point clouds")->required();
  render->add_option("-o,--output", r.output, "OUT.png")->required();
  render->add_option("--size", r.size, "Image size WxH (default 800x800)");
  render->add_option("--view", r.view, "front, side, top or iso")
      ->check(CLI::IsMember({"front", "side", "top", "iso"}));
  render->add_option("--azimuth", r.azimuth, "Camera angle around Z from the front, degrees");
  render->add_option("--elevation", r.elevation, "Camera angle above the horizon, degrees");
  render->add_flag("--perspective", r.perspective, "Perspective instead of orthographic");
  render->add_option("--background", r.background, "R,G,B (0-1 or 0-255), white or black");
  render->add_option("--ssaa", r.supersample, "Supersampling factor")->check(CLI::Range(1, 4));
  add_choice<lsys::core::Up>(*render, "--up", r.up,
                                up_axes(),
                                "A point cloud's up axis, as for extract: z (default), y or x");
  render->add_flag("--steps", r.steps, "Draw every derivation step 0..n into one contact sheet");
  render->add_flag("--same-scale", r.same_scale,
                   "With --steps: frame every panel like the last step, to show growth");
  add_geometry(*render, r.geometry);
  render->footer(kExitStatus);

  ScanCommand sc;
  CLI::App* scan = app.add_subcommand(
      "scan",
      "Scan a derived tree with a virtual laser scanner; write the cloud and true skeleton");
  scan->add_option("file", sc.file, "The .lsys file")->required();
  scan->add_option("-o,--output", sc.output, "CLOUD.ply (binary) or CLOUD.xyz")->required();
  scan->add_option("--truth", sc.truth, "SKELETON.csv: node_id,parent_id,x,y,z,radius")->required();
  scan->add_option("--max-points", sc.options.max_points,
                   fmt::format("Stop with an error when the cloud would pass N points (default "
                               "{}, sized to this machine's memory)",
                               lsys::scan::default_max_points()))
      ->check(CLI::PositiveNumber);
  scan->add_option("--stations", sc.options.stations, "Scanner stations around the tree")
      ->check(CLI::Range(1, 255));
  scan->add_option("--distance", sc.options.distance,
                   "Radius of the stations' circle (default: from the tree's size)");
  scan->add_option("--angular-step", sc.options.angular_step_deg, "Degrees between rays")
      ->check(CLI::PositiveNumber);
  scan->add_option("--noise", sc.options.noise_sigma, "Gaussian range noise, sigma")
      ->check(CLI::NonNegativeNumber);
  scan->add_option("--dropout", sc.options.dropout, "Probability that a return is lost")
      ->check(CLI::Range(0.0, 1.0));
  scan->add_flag("--mixed-pixels", sc.options.mixed_pixels, "Mixed-pixel points at silhouettes");
  add_choice<lsys::scan::Foliage>(*scan, "--foliage", sc.foliage.mode,
                                  {{"grammar", lsys::scan::Foliage::Grammar},
                                   {"none", lsys::scan::Foliage::None},
                                   {"synthetic", lsys::scan::Foliage::Synthetic}},
                                  "Leaf clutter: grammar (its own leaves, default), none, or "
                                  "synthetic leaves around twigs");
  scan->add_option("--leaf-size", sc.foliage.leaf_size, "Length of synthetic leaves")
      ->check(CLI::PositiveNumber);
  scan->add_option("--twig-radius", sc.foliage.twig_radius,
                   "Synthetic leaves grow on segments thinner than this radius")
      ->check(CLI::PositiveNumber);
  add_geometry(*scan, sc.geometry);
  scan->footer(kExitStatus);

  ExtractCommand ex;
  CLI::App* extract = app.add_subcommand(
      "extract",
      "Extract a tree's skeleton, topology tables and L-system from a point cloud (.xyz .txt "
      ".csv .asc .pts .ptx .ply .las)");
  extract->add_option("cloud", ex.cloud, "The point cloud")->required();
  extract->add_option("-o,--output", ex.output, "TREE.lsys: the grammar written")->required();
  add_choice<lsys::extract::Mode>(*extract, "--mode", ex.mode,
                                  {{"compact", lsys::extract::Mode::Compact},
                                   {"exact", lsys::extract::Mode::Exact}},
                                  "compact (default): a few productions per fork class with "
                                  "fitted statistics; exact: regrows the measured skeleton");
  add_choice<lsys::extract::Slicing>(*extract, "--slicing", ex.options.slicing,
                                     {{"geodesic", lsys::extract::Slicing::Geodesic},
                                      {"height", lsys::extract::Slicing::Height}},
                                     "geodesic (default): layers of distance from the root "
                                     "along the cloud; height: horizontal layers, as the paper "
                                     "does");
  extract->add_option("--interval", ex.options.interval,
                      "Layer interval in the cloud's units (default: 5 point spacings)")
      ->check(CLI::PositiveNumber);
  extract->add_option("--thickness", ex.options.thickness,
                      "Height slicing: the part of each layer fitted (default: the interval)")
      ->check(CLI::PositiveNumber);
  extract->add_option("--voxel", ex.options.voxel,
                      "Downsampling voxel (default: a quarter of the interval)")
      ->check(CLI::PositiveNumber);
  extract->add_option("--tables", ex.tables,
                      "DIR: write the paper's Tables 1-3 and the F(d,l,r,a) parameters as CSV");
  extract->add_option("--skeleton", ex.skeleton,
                      "SKELETON.csv: node_id,parent_id,x,y,z,radius in the cloud's frame");
  extract->add_option("--report", ex.report, "REPORT.json: what was measured and written");
  add_choice<lsys::core::Up>(*extract, "--up", ex.read.up,
                                up_axes(),
                                "The cloud's up axis: z (default), y or x");
  extract->add_flag("--skip-invalid", ex.read.skip_invalid,
                    "Drop points with a coordinate that is not finite or more than 1e7 from "
                    "the origin (and say how many) instead of stopping");
  extract->add_option("--max-points", ex.read.max_points,
                      fmt::format("Stop with an error when the cloud has more than N points "
                                  "(default {}, sized to this machine's memory)",
                                  lsys::core::default_max_points()))
      ->check(CLI::PositiveNumber);
  extract->add_option("--threads", ex.options.threads, "Worker threads (default: all cores)");
  extract->footer(kExitStatus);

  CompareCommand cmp;
  CLI::App* compare = app.add_subcommand(
      "compare", "Compare two skeletons (node_id,parent_id,x,y,z,radius CSV); print JSON metrics");
  compare->add_option("truth", cmp.truth, "The true skeleton")->required();
  compare->add_option("other", cmp.other, "The skeleton to judge")->required();
  compare->add_option("--tol", cmp.tolerance, "Match distance, in the files' units (default 0.02)")
      ->check(CLI::PositiveNumber);
  compare->add_option("--min-diameter", cmp.min_diameter,
                      "Also measure recall and fork recall over the truth's branches at least "
                      "this thick (\"thick\" in the JSON; default 0)")
      ->check(CLI::NonNegativeNumber);
  add_choice<lsys::skeleton::Radii>(*compare, "--radii", cmp.radii,
                                    {{"segment", lsys::skeleton::Radii::Segment},
                                     {"taper", lsys::skeleton::Radii::Taper}},
                                    "What a node's radius is: the edge's from its parent "
                                    "(segment, as 'lsys scan --truth' writes; default) or the "
                                    "branch's at the node, tapering along edges (taper, as "
                                    "PypeTree's models)");
  compare->footer(kExitStatus);

  std::string demo_output = "lsys-demo";
  CLI::App* demo = app.add_subcommand(
      "demo",
      "The main job on a built-in example: grow a tree, scan it, extract it, and render cloud | "
      "reconstruction");
  demo->add_option("-o,--output", demo_output,
                   "DIR for the cloud, skeletons, grammars, tables, reports and demo.png "
                   "(default lsys-demo)");
  demo->footer(kExitStatus);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
      std::string names;
      for (const CLI::App* sub : app.get_subcommands({}))
        names += (names.empty() ? "" : ", ") + sub->get_name();
      what = fmt::format("unknown command '{}' (the commands: {})", argv[1], names);
    }
    std::cerr << "lsys: " << what << "\nRun 'lsys --help' for usage.\n";
    return kUsage;
  }

  try {
    if (*derive) return run_derive(d);
    if (*check) return run_check(check_files);
    if (*format) return run_fmt(fmt_file, in_place, check_format);
    if (*mesh) return run_mesh(m);
    if (*render) return run_render(r);
    if (*scan) return run_scan(sc);
    if (*extract) return run_extract(ex);
    if (*compare) return run_compare(cmp);
    if (*demo) return run_demo(demo_output);
  } catch (const UsageError& e) {
    std::cerr << "lsys: " << e.what() << "\n";
    return kUsage;
  } catch (const lsys::core::InputError& e) {  // derivation, turtle, mesh, render, point cloud
    std::cerr << "lsys: error: " << e.what() << "\n";
    return kInvalid;
  } catch (const IoError& e) {
    std::cerr << "lsys: " << e.what() << "\n";
    return kIo;
  } catch (const std::filesystem::filesystem_error& e) {  // an output that cannot be written
    std::cerr << "lsys: " << e.what() << "\n";
    return kIo;
  } catch (const std::bad_alloc&) {
    std::cerr << "lsys: out of memory (lower the derivation length or --max-modules)\n";
    return kInvalid;
  } catch (const std::exception& e) {
    std::cerr << "lsys: internal error: " << e.what() << "\n";
    return kInternal;
  }
  return kUsage;
}
