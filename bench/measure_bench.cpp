// Wood volume and DBH against the truth: for each tree grammar of bench/trees but inleaf.lsys
// (or the grammars given), the truth from its wood mesh (tubes of 24 sides, the polygons left
// out): the volume the mesh encloses and the equivalent diameter of its section at breast
// height; then what lsys::extract::reconstruct measures from scans of the tree, bare and with
// synthetic leaves, at the standard level of bench/trees/scan-all.sh (3 stations, 2 mm
// noise, 0.04°).
//
// Breast height is kBreastHeight above the lowest point of the stem's first segment, where
// the extractor measures it above the stem's foot. The section is taken around the stem's
// axis at that height: the stem is the first segment and its continuations (of each, the
// first segment in index order that starts from it and is not lateral, the chain the
// mesher's tube follows), and the axis point is interpolated on the one that crosses the
// height. A stem that forks lower (all its children lateral) has no truth DBH.
//
// Usage: measure_bench [TREE.lsys...]
// Prints the truth of each tree, then one row per tree and condition (volume, DBH, their
// ratios to the truth, the points and the share of them on leaves, and the extractor's
// wood/leaf separation scored against the scanner's labels), then the mean and worst ratios
// per condition; progress on stderr.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <exception>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "lsys/compiler/compile.hpp"
#include "lsys/core/point_cloud.hpp"
#include "lsys/extractor/measure.hpp"
#include "lsys/extractor/reconstruct.hpp"
#include "lsys/grow/grow.hpp"
#include "lsys/mesh/measure.hpp"
#include "lsys/mesh/mesh.hpp"
#include "lsys/scan/scan.hpp"

namespace {

using namespace lsys;

constexpr int kTubeSides = 24;  // as scan-all.sh meshes the trees
// A horizontal section of the stem reaches a little past its radius where the stem leans or
// a joint ring is stretched; 1.5 radii keep it whole and leave out a branch's tube, except
// where the branch leaves within that distance.
constexpr double kSearchRadii = 1.5;

// The standard level of bench/trees/scan-all.sh.
scan::ScanOptions standard_scan(std::uint64_t seed) {
  scan::ScanOptions o;
  o.stations = 3;
  o.noise_sigma = 0.002;
  o.angular_step_deg = 0.04;
  o.seed = seed;
  return o;
}

// Where the stem's axis crosses a height: the axis point; the radius of the mesher's tube
// there (its rings have the segments' radii at the chain's ends and their means at joints,
// and the side runs straight between them); and the largest radius of the segments that
// make the tube there, the crossing one and its neighbours on the chain.
struct StemPoint {
  Eigen::Vector3d axis;
  double tube_radius = 0, widest = 0;
};

std::optional<StemPoint> stem_at(const geom::Geometry& g, double z) {
  const std::size_t n = g.segments.size();
  std::vector<std::int32_t> next(n, geom::kNone);
  for (std::size_t j = 0; j < n; ++j) {
    const std::int32_t p = g.segments[j].parent;
    if (p >= 0 && static_cast<std::size_t>(p) < n && !g.segments[j].lateral &&
        next[static_cast<std::size_t>(p)] == geom::kNone)
      next[static_cast<std::size_t>(p)] = static_cast<std::int32_t>(j);
  }
  std::optional<double> previous;  // the radius of the segment before on the chain
  std::int32_t i = n > 0 ? 0 : geom::kNone;
  for (std::size_t steps = 0; i != geom::kNone && steps < n; ++steps) {
    const geom::Segment& s = g.segments[static_cast<std::size_t>(i)];
    const std::int32_t after = next[static_cast<std::size_t>(i)];
    const double z0 = std::min(s.start.z(), s.end.z()), z1 = std::max(s.start.z(), s.end.z());
    if (z0 <= z && z <= z1 && z1 > z0) {
      const double t = (z - s.start.z()) / (s.end.z() - s.start.z());
      const double r_after =
          after != geom::kNone ? g.segments[static_cast<std::size_t>(after)].radius : s.radius;
      const double r_before = previous.value_or(s.radius);
      const double ring0 = (r_before + s.radius) / 2, ring1 = (s.radius + r_after) / 2;
      return StemPoint{s.start + t * (s.end - s.start), ring0 + t * (ring1 - ring0),
                       std::max({r_before, s.radius, r_after})};
    }
    previous = s.radius;
    i = after;
  }
  return std::nullopt;
}

struct Truth {
  double volume = 0;
  std::optional<double> dbh;
  double first_diameter = 0;            // twice the first segment's '!' radius
  std::optional<double> tube_diameter;  // twice the stem's tube radius at breast height
  std::size_t triangles = 0;
};

Truth truth_of(const geom::Geometry& wood, const mesh::Mesh& m) {
  Truth t;
  t.volume = mesh::enclosed_volume(m);
  t.triangles = m.triangle_count();
  if (wood.segments.empty()) return t;
  const geom::Segment& first = wood.segments.front();
  t.first_diameter = 2 * first.radius;
  const double breast = std::min(first.start.z(), first.end.z()) + extract::kBreastHeight;
  if (const std::optional<StemPoint> stem = stem_at(wood, breast)) {
    t.dbh = mesh::section_diameter(m, stem->axis, breast, kSearchRadii * stem->widest);
    t.tube_diameter = 2 * stem->tube_radius;
  }
  return t;
}

core::PointCloud point_cloud(const scan::Cloud& c) {
  core::PointCloud p;
  p.points.reserve(c.size());
  for (std::size_t i = 0; i < c.size(); ++i)
    p.points.emplace_back(c.xyz[3 * i], c.xyz[3 * i + 1], c.xyz[3 * i + 2]);
  return p;
}

// What the scan's per-point labels say of a cloud; a separation's score against them (given
// the points it kept as wood) would be computed here too.
// The share of the cloud on leaves, and the separation against those labels: of the points
// the extractor removed as leaves, the share that are leaves (precision), of the leaves the
// share removed (recall), and of the wood the share removed (wood lost).
struct LabelScore {
  double leaf_fraction = 0;
  std::optional<double> precision, recall, wood_lost;
};

std::optional<double> share(std::size_t part, std::size_t whole) {
  if (whole == 0) return std::nullopt;
  return static_cast<double>(part) / static_cast<double>(whole);
}

LabelScore score_labels(const std::vector<std::uint8_t>& leaf,
                        const std::vector<std::uint32_t>& removed) {
  LabelScore s;
  const auto leaves = static_cast<std::size_t>(std::count(leaf.begin(), leaf.end(), 1));
  s.leaf_fraction = share(leaves, leaf.size()).value_or(0);
  std::size_t hit = 0;
  for (const std::uint32_t i : removed) hit += leaf[i];
  s.precision = share(hit, removed.size());
  s.recall = share(hit, leaves);
  s.wood_lost = share(removed.size() - hit, leaf.size() - leaves);
  return s;
}

struct Row {
  std::string tree, condition;
  Truth truth;
  double volume = 0;
  std::optional<double> dbh;
  std::size_t points = 0;
  LabelScore labels;
  double seconds = 0;  // scan and extraction
};

Row measure_scan(const std::string& tree, const std::string& condition, const Truth& truth,
                 const mesh::Mesh& wood, const mesh::Mesh& leaves, std::uint64_t seed) {
  const auto t0 = std::chrono::steady_clock::now();
  fmt::print(stderr, "measure_bench: {} {}: scanning\n", tree, condition);
  const scan::Cloud scanned = scan::scan(wood, leaves, standard_scan(seed));
  fmt::print(stderr, "measure_bench: {} {}: extracting {} points\n", tree, condition,
             scanned.size());
  const extract::Reconstruction r =
      extract::reconstruct(point_cloud(scanned), extract::ReconstructOptions{});
  Row row;
  row.tree = tree;
  row.condition = condition;
  row.truth = truth;
  row.volume = r.measurements.volume_total;
  row.dbh = r.measurements.dbh;
  row.points = scanned.size();
  row.labels = score_labels(scanned.leaf, r.tree.leaves);
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return row;
}

std::vector<Row> measure_tree(const std::string& path) {
  const std::string tree = std::filesystem::path(path).stem().string();
  Compilation c = compile_file(path);
  if (!c.program) throw std::runtime_error(fmt::format("{} does not compile", path));
  const ir::Program& p = *c.program;
  grow::Options g;
  g.derive.steps = p.derivation_length;
  g.derive.seed = p.seed;
  const geom::Geometry grown = grow::grow(p, g).geometry;
  mesh::Options m;
  m.tube_sides = kTubeSides;
  geom::Geometry wood = grown;
  wood.polygons.clear();
  const mesh::Mesh wood_mesh = mesh::build(wood, m);
  const Truth truth = truth_of(wood, wood_mesh);
  fmt::print(stderr, "measure_bench: {}: {} segments, {} triangles\n", tree, grown.segments.size(),
             truth.triangles);

  scan::FoliageOptions f;
  f.mode = scan::Foliage::Synthetic;
  f.seed = p.seed;
  geom::Geometry leaves;
  leaves.polygons = scan::with_foliage(grown, f).polygons;
  const mesh::Mesh leaf_mesh = mesh::build(leaves, m);
  return {measure_scan(tree, "bare", truth, wood_mesh, mesh::Mesh{}, p.seed),
          measure_scan(tree, "leaves", truth, wood_mesh, leaf_mesh, p.seed)};
}

std::string value(const std::optional<double>& v, int digits) {
  return v ? fmt::format("{:.{}f}", *v, digits) : "-";
}

std::optional<double> ratio(const std::optional<double>& measured,
                            const std::optional<double>& truth) {
  if (!measured || !truth || !(*truth > 0)) return std::nullopt;
  return *measured / *truth;
}

// The truth of each tree, its DBH beside the stem's '!' diameters: the first segment's, and
// the tube's at breast height, of which a 24-gon's equivalent diameter is
// sqrt(12 sin(15°) / π) = 0.9943 times.
void print_truth(const std::vector<Row>& rows) {
  fmt::print(
      "| tree | triangles | volume m³ | DBH m | 2 r first m | DBH / 2 r first | 2 r tube m | DBH / "
      "2 r tube |\n");
  fmt::print("|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows) {
    if (r.condition != "bare") continue;
    const Truth& t = r.truth;
    fmt::print("| {} | {} | {:.4f} | {} | {:.4f} | {} | {} | {} |\n", r.tree, t.triangles, t.volume,
               value(t.dbh, 4), t.first_diameter, value(ratio(t.dbh, t.first_diameter), 3),
               value(t.tube_diameter, 4), value(ratio(t.dbh, t.tube_diameter), 4));
  }
}

void print_rows(const std::vector<Row>& rows) {
  fmt::print(
      "\n| tree | leaves | truth volume m³ | volume | ratio | truth DBH m | DBH | ratio | points "
      "| leaf share | removed: leaf precision | leaf recall | wood lost | s |\n");
  fmt::print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    fmt::print(
        "| {} | {} | {:.4f} | {:.4f} | {} | {} | {} | {} | {} | {:.3f} | {} | {} | {} | {:.1f} |\n",
        r.tree, r.condition, r.truth.volume, r.volume, value(ratio(r.volume, r.truth.volume), 3),
        value(r.truth.dbh, 4), value(r.dbh, 4), value(ratio(r.dbh, r.truth.dbh), 3), r.points,
        r.labels.leaf_fraction, value(r.labels.precision, 3), value(r.labels.recall, 3),
        value(r.labels.wood_lost, 3), r.seconds);
}

// The mean of the ratios and the one farthest from 1 (in log terms), with its tree.
void print_summary(const std::vector<Row>& rows, const std::string& condition) {
  struct Stat {
    double sum = 0, worst = 1;
    std::size_t n = 0;
    std::string worst_tree = "-";
    void add(const std::optional<double>& r, const std::string& tree) {
      if (!r) return;
      sum += *r;
      ++n;
      if (std::abs(std::log(*r)) > std::abs(std::log(worst))) {
        worst = *r;
        worst_tree = tree;
      }
    }
    std::string text() const {
      return n ? fmt::format("mean {:.3f}, worst {:.3f} ({})", sum / static_cast<double>(n), worst,
                             worst_tree)
               : "-";
    }
  } volume, dbh;
  for (const Row& r : rows) {
    if (r.condition != condition) continue;
    volume.add(ratio(r.volume, r.truth.volume), r.tree);
    dbh.add(ratio(r.dbh, r.truth.dbh), r.tree);
  }
  fmt::print("{}: volume ratio {}; DBH ratio {}\n", condition, volume.text(), dbh.text());
}

std::vector<std::string> default_trees() {
  std::vector<std::string> paths;
  for (const auto& e : std::filesystem::directory_iterator(LSYS_TREES_DIR))
    if (e.path().extension() == ".lsys" && e.path().filename() != "inleaf.lsys")
      paths.push_back(e.path().string());
  std::sort(paths.begin(), paths.end());
  return paths;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::vector<std::string> paths(argv + 1, argv + argc);
    if (paths.empty()) paths = default_trees();
    std::vector<Row> rows;
    for (const std::string& path : paths)
      for (Row& r : measure_tree(path)) rows.push_back(std::move(r));
    print_truth(rows);
    print_rows(rows);
    fmt::print("\n");
    print_summary(rows, "bare");
    print_summary(rows, "leaves");
  } catch (const std::exception& e) {
    fmt::print(stderr, "measure_bench: {}\n", e.what());
    return 1;
  }
}
