// lsys demo, the main job: grow a tree of the benchmark set, scan it with the virtual laser
// scanner, extract its skeleton and grammars from the cloud (reconstruct), measure the
// extraction against the true skeleton, and render "cloud | reconstruction" side by side.
#include <chrono>
#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "extract.hpp"
#include "lsys/skeleton/compare.hpp"
#include "lsys/skeleton/skeleton.hpp"
#include "render.hpp"
#include "scan.hpp"

namespace lsys::cli {

namespace fs = std::filesystem;

namespace {

// `lsys extract` of `cloud` as `c` says, timed from now.
extract::Reconstruction extract_to(const core::PointCloud& cloud, const ExtractCommand& c) {
  extract::Reconstruction r = reconstruct_and_write(cloud, c, std::chrono::steady_clock::now());
  std::cerr << summary(c.output, cloud, r);
  return r;
}

int run_demo(const std::string& dir) {
  const fs::path tree = fs::path(trees_dir()) / "honda.lsys";
  const fs::path out(dir);
  fs::create_directories(out);
  auto at = [&](const char* name) { return (out / name).string(); };
  std::cout << fmt::format("{}: Honda's monopodial tree in metres\n", tree.string());

  ScanCommand scan;
  scan.file = tree.string();
  scan.output = at("cloud.ply");
  scan.truth = at("truth.csv");
  scan.geometry.tube_sides = 24;
  scan.options.noise_sigma = 0.002;
  Compilation program;
  if (auto status = compile(scan.file, {}, program)) return *status;
  const Scanned scanned = scan_tree(*program.program, scan);
  write_scan(scanned, scan);

  // The cloud as `extract` reads it: the file just written, so that the demo measures what a
  // user of `lsys scan` and `lsys extract` gets.
  const core::PointCloud cloud = read_input_cloud(scan.output, {});
  ExtractCommand extract;
  extract.cloud = scan.output;
  extract.output = at("tree-exact.lsys");
  extract.mode = extract::Mode::Exact;
  extract.skeleton = at("skeleton.csv");
  extract.report = at("report-exact.json");
  const extract::Reconstruction exact = extract_to(cloud, extract);
  extract.output = at("tree.lsys");
  extract.mode = extract::Mode::Compact;
  extract.tables = at("tables");
  extract.report = at("report.json");
  extract_to(cloud, extract);

  const skeleton::Comparison k =
      skeleton::compare(scanned.truth, extract::file_skeleton(exact.tree, cloud), 0.02);
  std::cout << fmt::format(
      "  against the true skeleton (tol 2 cm): length recall {:.3f}, precision {:.3f}, fork "
      "recall {:.3f}, median radius error {:.3f}\n",
      k.recall, k.precision, k.fork_recall, k.radius_median.value_or(-1));

  RenderCommand render;
  render.inputs = {scan.output, at("tree-exact.lsys")};
  render.output = at("demo.png");
  render.size = "600x600";
  if (int status = run_render(render)) return status;
  std::cout << fmt::format("  {}: cloud | reconstruction; grammars {} (exact) and {} (compact)\n",
                           render.output, at("tree-exact.lsys"), at("tree.lsys"));
  return kOk;
}

std::function<int()> add_flags(CLI::App& app) {
  auto output = std::make_shared<std::string>("lsys-demo");
  app.add_option("-o,--output", *output,
                 "DIR for the cloud, skeletons, grammars, tables, reports and demo.png "
                 "(default lsys-demo)");
  return [output] { return run_demo(*output); };
}

}  // namespace

Command make_demo() {
  return {"demo",
          "The main job on a built-in example: grow a tree, scan it, extract it, and render cloud "
          "| reconstruction",
          add_flags};
}

}  // namespace lsys::cli
