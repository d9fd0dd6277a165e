// fidelity(): one grow → mesh → scan → compare_clouds per seed, and the mean of the results.
#include "lsys/scan/fidelity.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include <fmt/format.h>

#include "json.hpp"
#include "lsys/grow/grow.hpp"
#include "lsys/mesh/mesh.hpp"
#include "lsys/scan/scan.hpp"

namespace lsys::scan {

double fidelity_angular_step(const mesh::Mesh& m, const ScanOptions& o) {
  const Eigen::Vector3d station = station_positions(m, o).front();  // refuses an empty mesh
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = -lo;
  for (std::size_t i = 0; i + 2 < m.positions.size(); i += 3) {
    const Eigen::Vector3d p(m.positions[i], m.positions[i + 1], m.positions[i + 2]);
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  const Eigen::Vector3d centre = (lo + hi) / 2;
  const double distance = std::hypot(station.x() - centre.x(), station.y() - centre.y());
  const double voxel = (hi.z() - lo.z()) / kVoxelsPerHeight;
  const double step = voxel / (kRaysPerVoxel * distance) * 180 / std::numbers::pi;
  if (!(step > 0) || !std::isfinite(step))
    throw ScanError("fidelity: the tree has no height to choose the scan's angular step from");
  return step;
}

namespace {

core::PointCloud scan_of(const ir::Program& program, std::uint64_t seed,
                         const FidelityOptions& options) {
  grow::Options g;
  g.derive.steps = program.derivation_length;
  g.derive.seed = seed;
  g.derive.threads = options.threads;
  FoliageOptions bare;
  bare.mode = Foliage::None;
  const mesh::Mesh m = mesh::build(with_foliage(grow::grow(program, g).geometry, bare));
  ScanOptions o;
  o.stations = options.stations;
  o.threads = options.threads;
  o.seed = seed;
  o.angular_step_deg = fidelity_angular_step(m, o);
  const Cloud scanned = scan(m, o);
  core::PointCloud c;
  c.points.reserve(scanned.size());
  for (std::size_t i = 0; i < scanned.size(); ++i)
    c.points.emplace_back(scanned.xyz[3 * i], scanned.xyz[3 * i + 1], scanned.xyz[3 * i + 2]);
  return c;
}

CloudComparison mean_of(const std::vector<SeedFidelity>& seeds) {
  const auto n = static_cast<double>(seeds.size());
  CloudComparison m;
  double reference_points = 0, other_points = 0;
  auto add = [n](double& sum, double x) { sum += x / n; };
  for (const SeedFidelity& s : seeds) {
    const CloudComparison& c = s.comparison;
    add(m.height_ratio, c.height_ratio);
    add(m.crown_width_ratio, c.crown_width_ratio);
    add(m.iou_3d, c.iou_3d);
    add(m.silhouette_iou.front, c.silhouette_iou.front);
    add(m.silhouette_iou.side, c.silhouette_iou.side);
    add(m.silhouette_iou.top, c.silhouette_iou.top);
    add(m.silhouette_iou.mean, c.silhouette_iou.mean);
    add(m.profile_correlation, c.profile_correlation);
    add(m.reference_height, c.reference_height);
    add(m.other_height, c.other_height);
    add(m.reference_width, c.reference_width);
    add(m.other_width, c.other_width);
    add(m.voxel, c.voxel);
    add(reference_points, static_cast<double>(c.reference_points));
    add(other_points, static_cast<double>(c.other_points));
  }
  m.reference_points = static_cast<std::size_t>(std::llround(reference_points));
  m.other_points = static_cast<std::size_t>(std::llround(other_points));
  return m;
}

}  // namespace

core::PointCloud regrown_scan(const ir::Program& program, std::uint64_t seed,
                              const FidelityOptions& options) {
  try {
    return scan_of(program, seed, options);
  } catch (const core::InputError& e) {
    throw FidelityError(fmt::format("seed {}: {}", seed, e.what()));
  }
}

Fidelity fidelity(const ir::Program& program, const core::PointCloud& reference,
                  const FidelityOptions& options, const std::string& reference_name) {
  reference_shape(reference, reference_name);
  if (options.seeds.empty()) throw FidelityError("fidelity: no seeds to regrow the tree with");
  if (options.stations < 1 || options.stations > 255)
    throw FidelityError(
        fmt::format("fidelity: stations must be 1 to 255, not {}", options.stations));
  Fidelity f;
  for (std::uint64_t seed : options.seeds) {
    const core::PointCloud scanned = regrown_scan(program, seed, options);
    f.seeds.push_back({seed, compare_clouds(reference, scanned, reference_name,
                                            fmt::format("the regrown tree (seed {})", seed))});
  }
  f.mean = mean_of(f.seeds);
  return f;
}

std::string to_json(const Fidelity& f) {
  nlohmann::ordered_json seeds = nlohmann::ordered_json::array();
  for (const SeedFidelity& s : f.seeds) {
    nlohmann::ordered_json j = {{"seed", s.seed}};
    j.update(detail::json_of(s.comparison));
    seeds.push_back(j);
  }
  nlohmann::ordered_json j;
  j["seeds"] = seeds;
  j["mean"] = detail::json_of(f.mean);
  return j.dump(2);
}

}  // namespace lsys::scan
