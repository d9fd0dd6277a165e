// reconstruct(): skeleton, topology, grammar, regrowth check and report, in that order.
#include "lsys/extractor/reconstruct.hpp"

#include <algorithm>
#include <filesystem>

#include <fmt/format.h>

#include "lsys/compiler/compile.hpp"
#include "lsys/core/error.hpp"
#include "lsys/grow/grow.hpp"
#include "lsys/scan/fidelity.hpp"
#include "lsys/skeleton/compare.hpp"
#include "lsys/turtle/skeleton.hpp"

namespace lsys::extract {

namespace {

using Json = nlohmann::ordered_json;

// Fractions of the whole extraction: reading the cloud, then the stages of the skeleton.
constexpr double kRead = 0.05, kSkeleton = 0.8, kGrammar = 0.9, kRegrow = 0.95;
// The regrowth check's tolerance, in layer intervals: finer than a layer, coarser than noise.
constexpr double kRegrowthTolerance = 0.1;
// The virtual scanner's stations around a regrown tree.
constexpr int kStations = 3;

const char* mode_name(Mode m) {
  return m == Mode::Exact ? "exact" : "compact";
}

// The header's account of where the grammar came from and how.
Provenance provenance(const core::PointCloud& cloud, const ReconstructOptions& o,
                      const Stats& stats) {
  Provenance p;
  p.source = std::filesystem::path(o.source).filename().string();
  p.points = cloud.points.size();
  p.options = {
      fmt::format("mode {}", mode_name(o.mode)),
      fmt::format("slicing {}", o.skeleton.slicing == Slicing::Height ? "height" : "geodesic"),
      fmt::format("interval {:.4g}", stats.interval), fmt::format("voxel {:.4g}", stats.voxel)};
  if (cloud.up != core::Up::Z)
    p.options.push_back(fmt::format("up {}", cloud.up == core::Up::Y ? "y" : "x"));
  return p;
}

ir::Program compiled(const std::string& text) {
  Compilation c = compile_source("regrown.lsys", text);
  if (!c.program) throw core::InternalError("the written grammar does not compile");
  return std::move(*c.program);
}

// The grammar grown with seeds 1 to 3, scanned from kStations stations around it and
// compared with the tree's points (scan::fidelity): per seed and the mean.
Json fidelity(const ir::Program& p, const core::PointCloud& cloud, const Tree& tree,
              unsigned threads) {
  core::PointCloud reference;
  reference.origin = cloud.origin;
  reference.points.reserve(tree.points.size());
  for (std::uint32_t i : tree.points) reference.points.push_back(cloud.points[i]);
  scan::FidelityOptions o;
  o.stations = kStations;
  o.threads = threads;
  Json f = Json::parse(scan::to_json(scan::fidelity(p, reference, o, "the tree's points")));
  return {{"stations", kStations}, {"seeds", f["seeds"]}, {"mean", f["mean"]}};
}

// Grows the exact grammar and compares the turtle's skeleton with the extracted one (moved
// so that its root is at the origin, where the grammar grows from).
Json regrowth(const ir::Program& p, const Tree& tree, double tol) {
  grow::Options o;
  o.derive.steps = p.derivation_length;
  const grow::Grown r = grow::grow(p, o);
  const core::Skeleton grown = turtle::skeleton_of(r.geometry);
  core::Skeleton measured{tree.skeleton};
  const Eigen::Vector3d root = tree.skeleton.front().position;
  for (core::SkeletonNode& n : measured.nodes) n.position -= root;
  skeleton::Comparison k = skeleton::compare(measured, grown, tol);
  return {{"tolerance", tol},         {"modules", r.stats.modules}, {"recall", k.recall},
          {"precision", k.precision}, {"hausdorff", k.hausdorff},   {"fork_recall", k.fork_recall}};
}

Json topology(const Tree& tree, int layers) {
  Json classes = Json::object();
  for (const TopoNode& n : tree.nodes)
    classes[fork_class(n.children.size())] = classes.value(fork_class(n.children.size()), 0) + 1;
  return {{"skeleton_nodes", tree.skeleton.size()},
          {"nodes", tree.nodes.size()},
          {"segments", tree.segments.size()},
          {"layers", layers},
          {"classes", classes}};
}

Json report(const core::PointCloud& cloud, const ReconstructOptions& o, const Reconstruction& r) {
  const Stats& stats = r.stats;
  Json report;
  report["source"] = o.source;
  report["points"] = {
      {"read", cloud.points.size()}, {"skipped_invalid", cloud.skipped},
      {"kept", stats.kept},          {"noise", stats.noise},
      {"ground", stats.ground},      {"leaves", stats.leaves_removed ? stats.leaves : 0}};
  report["leaves"] = {
      {"mode", o.skeleton.leaves == Leaves::Auto   ? "auto"
               : o.skeleton.leaves == Leaves::Keep ? "keep"
                                                   : "remove"},
      {"classified", stats.leaves},
      {"fraction", stats.leaf_fraction},
      {"removed", stats.leaves_removed},
      {"method",
       "over the shortest paths from the root, the tufts that end them (no path goes on 2 "
       "layers) whose points spread off a line (linearity under 0.7) and that hang free "
       "(under 70% of their voxels touching the wood around them) are leaves; auto removes "
       "them when they hold at least 5% of the points"}};
  report["scales"] = {
      {"spacing", stats.spacing}, {"interval", stats.interval}, {"voxel", stats.voxel}};
  report["origin"] = {cloud.origin.x(), cloud.origin.y(), cloud.origin.z()};
  const Eigen::Vector3d root = core::to_file_frame(cloud, r.tree.skeleton.front().position);
  report["root"] = {root.x(), root.y(), root.z()};
  report["layers"] = stats.layers;
  report["sections"] = {{"fitted", stats.sections},
                        {"closed_contours", stats.closed},
                        {"pruned_twigs", stats.pruned}};
  const Taper& t = stats.taper;
  report["radii"] = {
      {"model", t.fitted ? "r = a * L^b, L the length of skeleton a node carries" : "none"},
      {"a", t.a},
      {"b", t.exponent},
      {"fitted_nodes", t.fitted_nodes},
      {"scatter", stats.scatter},
      {"resolved", t.resolved},
      {"bounded_nodes", t.bounded},
      {"method",
       "the tree's allometry (a branch's radius a power of the length it carries; the pipe model "
       "has b = 1/2), a and b fitted "
       "to the sections of at least 4 point spacings; a section thinner than what the cloud "
       "resolves (twice the points' scatter about the thick branches) takes at most the "
       "model's radius; none thicker than its parent"}};
  report["topology"] = topology(r.tree, r.layers);
  const std::size_t nodes = r.tree.skeleton.size();
  report["grammar"] = {
      {"mode", mode_name(o.mode)},
      {"productions", r.grammar.productions},
      {"symbols", r.grammar.symbols},
      {"derivation_length", r.grammar.layers},
      {"compression",
       nodes == 0 ? 0.0 : static_cast<double>(r.grammar.symbols) / static_cast<double>(nodes)}};
  return report;
}

}  // namespace

Reconstruction reconstruct(const core::PointCloud& cloud, const ReconstructOptions& o) {
  auto progress = [&](const std::string& stage, double f) {
    if (o.progress) o.progress(stage, f);
  };
  Options so = o.skeleton;
  so.progress = [&](const std::string& stage, double f) { progress(stage, kRead + kSkeleton * f); };
  Reconstruction r;
  try {
    r.tree = skeletonize(cloud, so, &r.stats);
    build_topology(r.tree);
    progress("writing the grammar", kGrammar);
    r.grammar = o.mode == Mode::Exact ? exact_grammar(r.tree, provenance(cloud, o, r.stats))
                                      : compact_grammar(r.tree, provenance(cloud, o, r.stats));
  } catch (const core::InputError& e) {
    throw core::InputError(fmt::format("{}: {}", o.source, e.what()));  // a cloud with no tree
  }
  r.text = text(r.grammar);
  for (const TopoNode& n : r.tree.nodes) {
    r.forks += n.children.size() >= 2;
    r.layers = std::max(r.layers, n.layer);
  }
  r.measurements = measure(r.tree, cloud);
  r.report = report(cloud, o, r);
  r.report["tree"] = to_json(r.measurements);
  progress("regrowing", kRegrow);
  const ir::Program grammar = compiled(r.text);
  Json grown = o.mode == Mode::Exact
                   ? regrowth(grammar, r.tree, r.stats.interval * kRegrowthTolerance)
                   : Json::object();
  try {
    grown["fidelity"] = fidelity(grammar, cloud, r.tree, o.skeleton.threads);
  } catch (const core::InputError& e) {  // e.g. a tree too small to scan: the grammar stands
    grown["fidelity"] = {{"error", e.what()}};
  }
  r.report["regrowth"] = std::move(grown);
  return r;
}

core::Skeleton file_skeleton(const Tree& tree, const core::PointCloud& cloud) {
  core::Skeleton s{tree.skeleton};
  for (core::SkeletonNode& n : s.nodes) n.position = core::to_file_frame(cloud, n.position);
  return s;
}

}  // namespace lsys::extract
