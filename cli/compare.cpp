// lsys compare: two skeletons (node_id,parent_id,x,y,z,radius CSV), two point clouds, or a
// point cloud and a grammar regrown and scanned to be measured against it; JSON metrics.
#include <iostream>
#include <memory>
#include <vector>

#include "commands.hpp"
#include "extract.hpp"
#include "lsys/scan/compare.hpp"
#include "lsys/scan/fidelity.hpp"
#include "lsys/skeleton/compare.hpp"
#include "lsys/skeleton/skeleton.hpp"

namespace lsys::cli {
namespace {

struct CompareCommand {
  std::string first, second;
  double tolerance = 0.02;  // skeletons
  double min_diameter = 0;
  core::Radii radii = core::Radii::Segment;
  core::Up up = core::Up::Z;  // clouds
  scan::FidelityOptions fidelity;
  DeriveArgs derive;  // -D, -n and --threads of the grammar regrown
  // The flags that apply to only some inputs, to refuse them for the others.
  std::vector<const CLI::Option*> skeleton_flags, cloud_flags, grammar_flags;
};

enum class Inputs { Skeletons, Clouds, CloudAndGrammar };

Inputs inputs_of(const CompareCommand& c) {
  const std::string a = lower_extension(c.first), b = lower_extension(c.second);
  if (a == ".csv" && b == ".csv") return Inputs::Skeletons;
  const bool cloud_a = a != ".csv" && is_cloud(c.first);
  const bool cloud_b = b != ".csv" && is_cloud(c.second);
  if (cloud_a && cloud_b) return Inputs::Clouds;
  const Dialect dialect = dialect_of(c.derive.dialect);
  const auto grammar = [&](const std::string& path, const std::string& ext) {
    return ext == ".lsys" || is_cpfg(path, dialect);
  };
  if (cloud_a && grammar(c.second, b)) return Inputs::CloudAndGrammar;
  if (grammar(c.first, a) && cloud_b)
    throw UsageError(
        fmt::format("compare {} {}: the cloud comes first (lsys compare CLOUD "
                    "GRAMMAR.lsys)",
                    c.first, c.second));
  throw UsageError(fmt::format(
      "compare {} {}: compare two skeletons (.csv), two point clouds (.xyz .txt .asc .pts .ptx "
      ".ply .las .laz .e57), or a point cloud and a grammar (.lsys, or cpfg's .l)",
      c.first, c.second));
}

// Refuses the flags of `flags` that were given, for inputs that take none of them.
void refuse(const std::vector<const CLI::Option*>& flags, const std::string& inputs) {
  for (const CLI::Option* f : flags)
    if (f->count() > 0)
      throw UsageError(fmt::format("{} does not apply to {}", f->get_name(), inputs));
}

int run_skeletons(const CompareCommand& c) {
  core::Skeleton truth = skeleton::read_csv(c.first);
  core::Skeleton other = skeleton::read_csv(c.second);
  std::cout << skeleton::to_json(
                   skeleton::compare(truth, other, c.tolerance, c.min_diameter, c.radii))
            << "\n";
  return kOk;
}

core::PointCloud read(const CompareCommand& c, const std::string& path) {
  core::ReadOptions r;
  r.up = c.up;
  return read_input_cloud(path, r);
}

int run_clouds(const CompareCommand& c) {
  const core::PointCloud a = read(c, c.first), b = read(c, c.second);
  std::cout << scan::to_json(scan::compare_clouds(a, b, c.first, c.second)) << "\n";
  return kOk;
}

int run_fidelity(const CompareCommand& c) {
  const core::PointCloud reference = read(c, c.first);
  Compilation comp;
  CompileOptions options = c.derive.compile_options();
  options.cpfg_window = true;  // the grammar is drawn
  if (auto status = compile(c.second, options, comp)) return *status;
  scan::FidelityOptions o = c.fidelity;
  o.threads = c.derive.threads;
  try {
    std::cout << scan::to_json(scan::fidelity(*comp.program, reference, o, c.first)) << "\n";
  } catch (const scan::FidelityError& e) {
    throw core::InputError(fmt::format("{}: {}", c.second, e.what()));
  }
  return kOk;
}

int run_compare(const CompareCommand& c) {
  switch (inputs_of(c)) {
    case Inputs::Skeletons:
      refuse(c.cloud_flags, "skeletons");
      refuse(c.grammar_flags, "two skeletons");
      return run_skeletons(c);
    case Inputs::Clouds:
      refuse(c.skeleton_flags, "point clouds");
      refuse(c.grammar_flags, "two point clouds");
      return run_clouds(c);
    case Inputs::CloudAndGrammar:
      refuse(c.skeleton_flags, "a point cloud and a grammar");
      return run_fidelity(c);
  }
  return kInternal;
}

void add_skeleton_flags(CLI::App& app, CompareCommand& c) {
  c.skeleton_flags.push_back(
      app.add_option("--tol", c.tolerance,
                     "Skeletons: match distance, in the files' units (default 0.02)")
          ->check(CLI::PositiveNumber));
  c.skeleton_flags.push_back(
      app.add_option("--min-diameter", c.min_diameter,
                     "Skeletons: also measure recall and fork recall over the truth's branches "
                     "at least this thick (\"thick\" in the JSON; default 0)")
          ->check(CLI::NonNegativeNumber));
  c.skeleton_flags.push_back(add_choice<core::Radii>(
      app, "--radii", c.radii, {{"segment", core::Radii::Segment}, {"taper", core::Radii::Taper}},
      "Skeletons: what a node's radius is: the edge's from its parent (segment, as 'lsys scan "
      "--truth' writes; default) or the branch's at the node, tapering along edges (taper, as "
      "PypeTree's models)"));
}

void add_cloud_flags(CLI::App& app, CompareCommand& c) {
  c.cloud_flags.push_back(add_choice<core::Up>(app, "--up", c.up, up_axes(),
                                               "Clouds: their up axis: z (default), y or x"));
  c.grammar_flags.push_back(
      app.add_option("--seeds", c.fidelity.seeds,
                     "Cloud and grammar: the seeds to regrow the grammar with, one comparison "
                     "each (default 1,2,3)")
          ->delimiter(',')
          ->expected(1, -1)
          ->check(CLI::Validator(
              [](const std::string& seed) {
                return seed.empty() ? std::string("a seed is a number, not empty") : "";
              },
              "")));
  c.grammar_flags.push_back(
      app.add_option("--stations", c.fidelity.stations,
                     "Cloud and grammar: scanner stations around the regrown tree (default 3)")
          ->check(CLI::Range(1, 255)));
  c.grammar_flags.push_back(app.add_option("-D,--define", c.derive.defines,
                                           "Cloud and grammar: override a define of the grammar: "
                                           "NAME=VALUE (repeatable)"));
  c.grammar_flags.push_back(
      app.add_option("-n,--derivation-length", c.derive.steps,
                     "Cloud and grammar: derivation steps (overrides 'derivation length:')"));
  c.grammar_flags.push_back(
      app.add_option("--threads", c.derive.threads,
                     "Cloud and grammar: threads to regrow and scan with (default: every core)")
          ->check(CLI::Range(1u, 1024u)));
}

std::function<int()> add_flags(CLI::App& app) {
  auto c = std::make_shared<CompareCommand>();
  app.add_option("first", c->first, "TRUTH.csv (a skeleton) or the reference point cloud")
      ->required();
  app.add_option("second", c->second,
                 "OTHER.csv (a skeleton), a point cloud, or a GRAMMAR.lsys (or cpfg .l) to regrow, "
                 "scan and "
                 "compare with the reference cloud")
      ->required();
  add_skeleton_flags(app, *c);
  add_cloud_flags(app, *c);
  app.footer(
      "Two skeletons (.csv: node_id,parent_id,x,y,z,radius): length recall and precision,\n"
      "Chamfer, Hausdorff, radius and fork measures. Two point clouds (.xyz .txt .asc .pts .ptx\n"
      ".ply .las .laz .e57; a .csv is a skeleton here): each aligned at its stem foot, the height "
      "and\n"
      "crown width ratios (second / first), the 3-D voxel IoU (voxel: the first's height / 25),\n"
      "the front, side and top silhouette IoU and the height-profile correlation. A cloud and\n"
      "a grammar: the grammar grown with each seed, scanned by the virtual scanner (no noise,\n"
      "no foliage) and compared with the cloud as two clouds are; per seed and the mean.\n\n" +
      app.get_footer());
  return [c] { return run_compare(*c); };
}

}  // namespace

Command make_compare() {
  return {"compare",
          "Compare two skeletons (CSV), two point clouds, or a point cloud and a grammar "
          "regrown to match it; print JSON metrics",
          add_flags};
}

}  // namespace lsys::cli
