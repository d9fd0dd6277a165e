// lsys extract: a point cloud → skeleton, topology tables and a .lsys grammar (exact or
// compact), with a progress bar on a terminal, a one-line summary and a JSON report. In exact
// mode the grammar is derived again and its skeleton compared with the extracted one.
#include "extract.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "lsys/derive/derive.hpp"
#include "lsys/extractor/emit.hpp"
#include "lsys/core/files.hpp"
#include "lsys/scan/scan.hpp"
#include "lsys/skeleton/compare.hpp"
#include "lsys/skeleton/skeleton.hpp"
#include "lsys/turtle/turtle.hpp"

namespace lsys::cli {
namespace {

using Json = nlohmann::ordered_json;

// A progress bar on stderr when it is a terminal; nothing otherwise.
class Progress {
 public:
  Progress() : on_(isatty(STDERR_FILENO) != 0) {}
  ~Progress() { clear(); }
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void operator()(const std::string& stage, double fraction) {
    if (!on_) return;
    const int width = 30, done = static_cast<int>(fraction * width + 0.5);
    const std::string bar = std::string(static_cast<std::size_t>(done), '#') +
                            std::string(static_cast<std::size_t>(width - done), '.');
    std::fprintf(stderr, "\r[%s] %3d%% %-22s", bar.c_str(), static_cast<int>(fraction * 100 + 0.5),
                 stage.c_str());
    std::fflush(stderr);
    shown_ = true;
  }
  void clear() {
    if (!shown_) return;
    std::fprintf(stderr, "\r%60s\r", "");
    std::fflush(stderr);
    shown_ = false;
  }

 private:
  bool on_;
  bool shown_ = false;
};

skeleton::Skeleton file_skeleton(const extract::Tree& tree, const core::PointCloud& cloud) {
  skeleton::Skeleton s;
  for (std::size_t i = 0; i < tree.skeleton.size(); ++i) {
    const extract::SkeletonNode& n = tree.skeleton[i];
    s.nodes.push_back({static_cast<std::int64_t>(i), static_cast<std::int64_t>(n.parent),
                       core::to_file_frame(cloud, n.position), n.radius});
  }
  return s;
}

// Derives the exact grammar and compares the turtle's skeleton with the extracted one (moved
// so that its root is at the origin, where the grammar grows from).
Json regrowth(const std::string& text, const extract::Tree& tree, double tol) {
  Compilation c = compile_source("regrown.lsys", text);
  if (!c.program) throw std::logic_error("the exact grammar does not compile");
  derive::Options o;
  o.steps = c.program->derivation_length;
  derive::Result r = derive::derive(*c.program, o);
  std::vector<scan::TruthNode> truth = scan::truth_skeleton(
      turtle::interpret(*c.program, derive::interpret(*c.program, r.string, o), {}));
  skeleton::Skeleton grown, measured;
  for (const auto& n : truth) grown.nodes.push_back({n.id, n.parent, n.position, n.radius});
  const Eigen::Vector3d root = tree.skeleton.front().position;
  for (std::size_t i = 0; i < tree.skeleton.size(); ++i)
    measured.nodes.push_back({static_cast<std::int64_t>(i),
                              static_cast<std::int64_t>(tree.skeleton[i].parent),
                              tree.skeleton[i].position - root, tree.skeleton[i].radius});
  skeleton::Comparison k = skeleton::compare(measured, grown, tol);
  return {{"tolerance", tol},         {"modules", r.stats.modules}, {"recall", k.recall},
          {"precision", k.precision}, {"hausdorff", k.hausdorff},   {"fork_recall", k.fork_recall}};
}

// The header's account of where the grammar came from and how.
extract::Provenance from(const ExtractCommand& c, const core::PointCloud& cloud,
                         const extract::Stats& stats) {
  extract::Provenance p;
  p.source = std::filesystem::path(c.cloud).filename().string();
  p.points = cloud.points.size();
  p.options = {fmt::format("mode {}", c.mode == extract::Mode::Exact ? "exact" : "compact"),
               fmt::format("slicing {}",
                           c.options.slicing == extract::Slicing::Height ? "height" : "geodesic"),
               fmt::format("interval {:.4g}", stats.interval),
               fmt::format("voxel {:.4g}", stats.voxel)};
  if (c.read.up != core::Up::Z)
    p.options.push_back(fmt::format("up {}", c.read.up == core::Up::Y ? "y" : "x"));
  return p;
}

std::function<int()> add_flags(CLI::App& app) {
  auto c = std::make_shared<ExtractCommand>();
  app.add_option("cloud", c->cloud, "The point cloud")->required();
  app.add_option("-o,--output", c->output, "TREE.lsys: the grammar written")->required();
  add_choice<extract::Mode>(app, "--mode", c->mode,
                            {{"compact", extract::Mode::Compact}, {"exact", extract::Mode::Exact}},
                            "compact (default): a few productions per fork class with "
                            "fitted statistics; exact: regrows the measured skeleton");
  add_choice<extract::Slicing>(
      app, "--slicing", c->options.slicing,
      {{"geodesic", extract::Slicing::Geodesic}, {"height", extract::Slicing::Height}},
      "geodesic (default): layers of distance from the root along the cloud; height: "
      "horizontal layers, as the paper does");
  app.add_option("--interval", c->options.interval,
                 "Layer interval in the cloud's units (default: 5 point spacings)")
      ->check(CLI::PositiveNumber);
  app.add_option("--thickness", c->options.thickness,
                 "Height slicing: the part of each layer fitted (default: the interval)")
      ->check(CLI::PositiveNumber);
  app.add_option("--voxel", c->options.voxel,
                 "Downsampling voxel (default: a quarter of the interval)")
      ->check(CLI::PositiveNumber);
  app.add_option("--tables", c->tables,
                 "DIR: write the paper's Tables 1-3 and the F(d,l,r,a) parameters as CSV");
  app.add_option("--skeleton", c->skeleton,
                 "SKELETON.csv: node_id,parent_id,x,y,z,radius in the cloud's frame");
  app.add_option("--report", c->report, "REPORT.json: what was measured and written");
  add_choice<core::Up>(app, "--up", c->read.up, up_axes(),
                          "The cloud's up axis: z (default), y or x");
  app.add_flag("--skip-invalid", c->read.skip_invalid,
               "Drop points with a coordinate that is not finite or more than 1e7 from "
               "the origin (and say how many) instead of stopping");
  app.add_option("--max-points", c->read.max_points,
                 fmt::format("Stop with an error when the cloud has more than N points "
                             "(default {}, sized to this machine's memory)",
                             core::default_max_points()))
      ->check(CLI::PositiveNumber);
  app.add_option("--threads", c->options.threads, "Worker threads (default: all cores)");
  return [c] { return run_extract(*c); };
}

}  // namespace

int run_extract(const ExtractCommand& c) {
  if (lower_extension(c.output) != ".lsys")
    throw UsageError(fmt::format("-o {}: the grammar is a .lsys file", c.output));
  check_output("-o", c.output, {c.cloud});
  check_output("--skeleton", c.skeleton, {c.cloud});
  check_output("--report", c.report, {c.cloud});
  check_output_folder("--tables", c.tables);
  if (!c.skeleton.empty() && lower_extension(c.skeleton) != ".csv")
    throw UsageError(fmt::format("--skeleton {}: the skeleton is a .csv file", c.skeleton));
  const auto start = std::chrono::steady_clock::now();
  Progress progress;
  progress("reading", 0);
  core::PointCloud cloud;
  try {
    cloud = core::read_cloud(c.cloud, c.read);
  } catch (const core::CloudUnreadable& e) {
    throw IoError(e.what());
  }
  if (cloud.skipped > 0)
    std::cerr << fmt::format(
        "{}: skipped {} invalid points (a coordinate not finite or more than 1e7 away)\n", c.cloud,
        cloud.skipped);
  extract::Options o = c.options;
  o.progress = [&](const std::string& stage, double f) { progress(stage, 0.05 + 0.8 * f); };
  extract::Stats stats;
  extract::Tree tree;
  extract::Grammar g;
  try {
    tree = extract::skeletonize(cloud, o, &stats);
    extract::build_topology(tree);
    progress("writing the grammar", 0.9);
    g = c.mode == extract::Mode::Exact ? extract::exact_grammar(tree, from(c, cloud, stats))
                                       : extract::compact_grammar(tree, from(c, cloud, stats));
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("{}: {}", c.cloud, e.what()));  // a cloud with no tree in it
  }
  const std::string text = extract::text(g);

  Json report;
  report["source"] = c.cloud;
  report["points"] = {{"read", cloud.points.size()},
                      {"skipped_invalid", cloud.skipped},
                      {"kept", stats.kept},
                      {"noise", stats.noise},
                      {"ground", stats.ground}};
  report["scales"] = {
      {"spacing", stats.spacing}, {"interval", stats.interval}, {"voxel", stats.voxel}};
  report["origin"] = {cloud.origin.x(), cloud.origin.y(), cloud.origin.z()};
  const Eigen::Vector3d root = core::to_file_frame(cloud, tree.skeleton.front().position);
  report["root"] = {root.x(), root.y(), root.z()};
  report["layers"] = stats.layers;
  report["sections"] = {{"fitted", stats.sections},
                        {"closed_contours", stats.closed},
                        {"pruned_twigs", stats.pruned}};
  Json classes = Json::object();
  int layers = 0;
  for (const extract::TopoNode& n : tree.nodes) {
    classes[extract::fork_class(n.children.size())] =
        classes.value(extract::fork_class(n.children.size()), 0) + 1;
    layers = std::max(layers, n.layer);
  }
  report["topology"] = {{"skeleton_nodes", tree.skeleton.size()},
                        {"nodes", tree.nodes.size()},
                        {"segments", tree.segments.size()},
                        {"layers", layers},
                        {"classes", classes}};
  report["grammar"] = {
      {"mode", c.mode == extract::Mode::Exact ? "exact" : "compact"},
      {"productions", g.productions},
      {"symbols", g.symbols},
      {"derivation_length", g.layers},
      {"compression", tree.skeleton.empty() ? 0.0
                                            : static_cast<double>(g.symbols) /
                                                  static_cast<double>(tree.skeleton.size())}};
  if (c.mode == extract::Mode::Exact) {
    progress("regrowing", 0.95);
    report["regrowth"] = regrowth(text, tree, stats.interval / 10);
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report["seconds"] = seconds;

  Outputs out;
  out.write(c.output, [&] { core::write_file_atomically(c.output, text); });
  if (!c.skeleton.empty()) {
    try {
      out.write(c.skeleton, [&] { skeleton::write_csv(file_skeleton(tree, cloud), c.skeleton); });
    } catch (const skeleton::SkeletonError& e) {
      throw IoError(e.what());
    }
  }
  if (!c.tables.empty())
    out.write(c.tables, [&] {
      extract::write_tables(tree, c.tables, [&](const Eigen::Vector3d& p) {
        return core::to_file_frame(cloud, p);
      });
    });
  if (!c.report.empty())
    out.write(c.report, [&] { core::write_file_atomically(c.report, report.dump(2) + "\n"); });
  out.keep();
  progress.clear();
  std::size_t forks = 0;
  for (const extract::TopoNode& n : tree.nodes) forks += n.children.size() >= 2;
  std::cerr << fmt::format(
      "{}: {} points{} → {} cross-sections, {} forks, {} layers; {} grammar of {} productions "
      "and {} symbols in {:.2f} s\n",
      c.output, cloud.points.size(),
      stats.ground > 0 ? fmt::format(" ({} of them ground, removed)", stats.ground) : "",
      tree.skeleton.size(), forks, layers, c.mode == extract::Mode::Exact ? "exact" : "compact",
      g.productions, g.symbols, seconds);
  return kOk;
}

Command make_extract() {
  return {"extract",
          "Extract a tree's skeleton, topology tables and L-system from a point cloud (.xyz .txt "
          ".csv .asc .pts .ptx .ply .las)",
          add_flags};
}

}  // namespace lsys::cli
