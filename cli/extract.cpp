// lsys extract: reads a point cloud, calls extract::reconstruct (skeleton, topology tables, a
// .lsys grammar, exact or compact, and the report, with the regrowth check) and
// writes what the flags name, with a progress bar on a terminal and a one-line summary.
#include "extract.hpp"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "lsys/core/files.hpp"
#include "lsys/extractor/emit.hpp"
#include "lsys/skeleton/skeleton.hpp"

namespace lsys::cli {
namespace {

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
  add_choice<extract::Leaves>(
      app, "--leaves", c->options.leaves,
      {{"auto", extract::Leaves::Auto},
       {"keep", extract::Leaves::Keep},
       {"remove", extract::Leaves::Remove}},
      "auto (default): remove the leaves where they are detected (5% of the points or more); "
      "keep: every point is wood; remove: always remove what is classified as leaves");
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
  app.add_option("--measurements", c->measurements,
                 "FILE.csv: the tree's DBH, height, crown base and projection area, volume and "
                 "branches by order, as a header and one row");
  app.add_option("--qsm", c->qsm,
                 "FILE.csv: the skeleton as a cylinder model in TreeQSM's text layout "
                 "(radius,length,start_x..z,axis_x..z,parent,extension,branch,branch_order,"
                 "position_in_branch)");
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

core::PointCloud read_input_cloud(const std::string& path, const core::ReadOptions& read) {
  core::PointCloud cloud;
  try {
    cloud = core::read_cloud(path, read);
  } catch (const core::CloudUnreadable& e) {
    throw IoError(e.what());
  }
  if (cloud.skipped > 0)
    std::cerr << fmt::format(
        "{}: skipped {} invalid points (a coordinate not finite or more than 1e7 away)\n", path,
        cloud.skipped);
  return cloud;
}

namespace {

void write_reconstruction(const extract::Reconstruction& r, const core::PointCloud& cloud,
                          const ExtractCommand& c) {
  Outputs out;
  out.write(c.output, [&] { core::write_file_atomically(c.output, r.text); });
  if (!c.skeleton.empty()) {
    try {
      out.write(c.skeleton,
                [&] { skeleton::write_csv(extract::file_skeleton(r.tree, cloud), c.skeleton); });
    } catch (const skeleton::SkeletonError& e) {
      throw IoError(e.what());
    }
  }
  if (!c.tables.empty())
    out.write(c.tables, [&] {
      extract::write_tables(r.tree, c.tables, [&](const Eigen::Vector3d& p) {
        return core::to_file_frame(cloud, p);
      });
    });
  if (!c.report.empty())
    out.write(c.report, [&] { core::write_file_atomically(c.report, r.report.dump(2) + "\n"); });
  if (!c.measurements.empty())
    out.write(c.measurements,
              [&] { extract::write_measurements_csv(r.measurements, c.cloud, c.measurements); });
  if (!c.qsm.empty())
    out.write(c.qsm, [&] {
      extract::write_qsm_csv(extract::cylinders(r.tree), c.qsm, [&](const Eigen::Vector3d& p) {
        return core::to_file_frame(cloud, p);
      });
    });
  out.keep();
}

}  // namespace

extract::Reconstruction reconstruct_and_write(
    const core::PointCloud& cloud, const ExtractCommand& c,
    std::chrono::steady_clock::time_point start,
    const std::function<void(const std::string&, double)>& progress) {
  extract::ReconstructOptions o;
  o.mode = c.mode;
  o.skeleton = c.options;
  o.source = c.cloud;
  o.progress = progress;
  extract::Reconstruction r = extract::reconstruct(cloud, o);
  r.report["seconds"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  write_reconstruction(r, cloud, c);
  return r;
}

std::string summary(const std::string& output, const core::PointCloud& cloud,
                    const extract::Reconstruction& r) {
  const auto& fidelity = r.report["regrowth"]["fidelity"];
  auto value = [](const nlohmann::ordered_json& v) {  // null: not a number (a ratio of 0 / 0)
    return v.is_number() ? v.get<double>() : std::nan("");
  };
  const std::string regrown =
      fidelity.contains("mean")
          ? fmt::format("height {:.2f}, crown width {:.2f}, 3-D IoU {:.2f}, silhouette IoU {:.2f}",
                        value(fidelity["mean"]["height_ratio"]),
                        value(fidelity["mean"]["crown_width_ratio"]),
                        value(fidelity["mean"]["iou_3d"]),
                        value(fidelity["mean"]["silhouette_iou"]["mean"]))
          : "not measured: " + fidelity["error"].get<std::string>();
  return fmt::format(
      "{}: {} points{} → {} cross-sections, {} forks, {} layers; {} grammar of {} productions "
      "and {} symbols in {:.2f} s\n  regrown and scanned against the cloud: {}\n",
      output, cloud.points.size(),
      r.stats.ground > 0 ? fmt::format(" ({} of them ground, removed)", r.stats.ground) : "",
      r.tree.skeleton.size(), r.forks, r.layers, r.report["grammar"]["mode"].get<std::string>(),
      r.grammar.productions, r.grammar.symbols, r.report["seconds"].get<double>(), regrown);
}

int run_extract(const ExtractCommand& c) {
  if (lower_extension(c.output) != ".lsys")
    throw UsageError(fmt::format("-o {}: the grammar is a .lsys file", c.output));
  check_output("-o", c.output, {c.cloud});
  check_output("--skeleton", c.skeleton, {c.cloud});
  check_output("--report", c.report, {c.cloud});
  check_output("--measurements", c.measurements, {c.cloud});
  check_output("--qsm", c.qsm, {c.cloud});
  check_output_folder("--tables", c.tables);
  if (!c.skeleton.empty() && lower_extension(c.skeleton) != ".csv")
    throw UsageError(fmt::format("--skeleton {}: the skeleton is a .csv file", c.skeleton));
  const auto start = std::chrono::steady_clock::now();
  Progress progress;
  progress("reading", 0);
  const core::PointCloud cloud = read_input_cloud(c.cloud, c.read);
  const extract::Reconstruction r = reconstruct_and_write(
      cloud, c, start, [&](const std::string& stage, double f) { progress(stage, f); });
  progress.clear();
  std::cerr << summary(c.output, cloud, r);
  return kOk;
}

Command make_extract() {
  return {"extract",
          "Extract a tree's skeleton, topology tables and L-system from a point cloud (.xyz .txt "
          ".csv .asc .pts .ptx .ply .las .laz .e57)",
          add_flags};
}

}  // namespace lsys::cli
