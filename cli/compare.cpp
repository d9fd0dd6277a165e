// lsys compare: two skeletons (node_id,parent_id,x,y,z,radius), metrics as JSON.
#include <iostream>
#include <memory>

#include "commands.hpp"
#include "lsys/skeleton/compare.hpp"
#include "lsys/skeleton/skeleton.hpp"

namespace lsys::cli {
namespace {

struct CompareCommand {
  std::string truth, other;
  double tolerance = 0.02;
  double min_diameter = 0;
  core::Radii radii = core::Radii::Segment;
};

int run_compare(const CompareCommand& c) {
  core::Skeleton truth = skeleton::read_csv(c.truth);
  core::Skeleton other = skeleton::read_csv(c.other);
  std::cout << skeleton::to_json(
                   skeleton::compare(truth, other, c.tolerance, c.min_diameter, c.radii))
            << "\n";
  return kOk;
}

std::function<int()> add_flags(CLI::App& app) {
  auto c = std::make_shared<CompareCommand>();
  app.add_option("truth", c->truth, "The true skeleton")->required();
  app.add_option("other", c->other, "The skeleton to judge")->required();
  app.add_option("--tol", c->tolerance, "Match distance, in the files' units (default 0.02)")
      ->check(CLI::PositiveNumber);
  app.add_option("--min-diameter", c->min_diameter,
                 "Also measure recall and fork recall over the truth's branches at least "
                 "this thick (\"thick\" in the JSON; default 0)")
      ->check(CLI::NonNegativeNumber);
  add_choice<core::Radii>(app, "--radii", c->radii,
                          {{"segment", core::Radii::Segment}, {"taper", core::Radii::Taper}},
                          "What a node's radius is: the edge's from its parent "
                          "(segment, as 'lsys scan --truth' writes; default) or the "
                          "branch's at the node, tapering along edges (taper, as "
                          "PypeTree's models)");
  return [c] { return run_compare(*c); };
}

}  // namespace

Command make_compare() {
  return {"compare",
          "Compare two skeletons (node_id,parent_id,x,y,z,radius CSV); print JSON metrics",
          add_flags};
}

}  // namespace lsys::cli
