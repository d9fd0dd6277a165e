// measure() and cylinders(): a forester's measures of the extracted tree; and the writers of
// its measurement row and its cylinder model.
#include "lsys/extractor/measure.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "axes.hpp"
#include "dbh.hpp"
#include "lsys/core/files.hpp"

namespace lsys::extract {
namespace {

using Json = nlohmann::ordered_json;

constexpr double kCrownShare = 0.02;  // the crown starts at a branch carrying this share

// The area of the convex hull of p (monotone chain).
double hull_area(std::vector<Eigen::Vector2d> p) {
  if (p.size() < 3) return 0;
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  double area = 0;
  for (std::size_t i = 0; i + 1 < k; ++i) area += h[i].x() * h[i + 1].y() - h[i + 1].x() * h[i].y();
  return std::abs(area) / 2;
}

Eigen::Vector3d point(const core::PointCloud& cloud, std::uint32_t i) {
  return cloud.points[i].cast<double>();
}

// One cylinder a skeleton edge, axis by axis (the stem first), each along its axis.
std::vector<QsmCylinder> cylinders_of(const Tree& tree, const std::vector<Axis>& axes) {
  std::vector<QsmCylinder> out;
  std::vector<std::size_t> ending(tree.skeleton.size(), 0);  // the cylinder ending at a node
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const Axis& a = axes[k];
    for (std::size_t i = 1; i < a.nodes.size(); ++i) {
      const core::SkeletonNode &from = tree.skeleton[a.nodes[i - 1]],
                               &to = tree.skeleton[a.nodes[i]];
      QsmCylinder c;
      const Eigen::Vector3d d = to.position - from.position;
      c.radius = to.radius;
      c.length = d.norm();
      c.start = from.position;
      if (c.length > 0) c.axis = d / c.length;
      c.parent = ending[a.nodes[i - 1]];
      c.branch = k + 1;
      c.branch_order = a.order;
      c.position_in_branch = i;
      out.push_back(c);
      ending[a.nodes[i]] = out.size();
      if (i > 1) out[out.size() - 2].extension = out.size();
    }
  }
  return out;
}

}  // namespace

Measurements measure(const Tree& tree, const core::PointCloud& cloud) {
  Measurements m;
  const std::vector<Axis> axes = axes_of(tree);
  const Eigen::Vector3d foot = tree.skeleton.front().position;
  // Height and crown from the wood and the leaves alike.
  std::vector<std::uint32_t> all = tree.points;
  all.insert(all.end(), tree.leaves.begin(), tree.leaves.end());
  for (std::uint32_t i : all) m.height = std::max(m.height, point(cloud, i).z() - foot.z());
  measure_dbh(tree, cloud, axes.front(), m);
  for (const Axis& a : axes) {
    if (a.parent == 0 && a.carried >= kCrownShare * axes.front().carried) {
      const Eigen::Vector3d start = a.points.front();
      m.crown_base = std::min(m.crown_base.value_or(start.z()), start.z());
    }
    const auto o = static_cast<std::size_t>(a.order);
    if (m.length_by_order.size() <= o) m.length_by_order.resize(o + 1, 0);
    m.length_by_order[o] += a.length();
    if (o > 0) {
      if (m.branch_count_by_order.size() < o) m.branch_count_by_order.resize(o, 0);
      ++m.branch_count_by_order[o - 1];
    }
  }
  std::vector<Eigen::Vector2d> crown;
  for (std::uint32_t i : all) {
    const Eigen::Vector3d p = point(cloud, i);
    if (p.z() - foot.z() >= m.crown_base.value_or(0)) crown.push_back(p.head<2>());
  }
  m.crown_projection_area = hull_area(std::move(crown));
  for (const QsmCylinder& c : cylinders_of(tree, axes)) {
    const double v = M_PI * c.radius * c.radius * c.length;
    (c.branch == 1 ? m.volume_trunk : m.volume_branches) += v;
  }
  m.volume_total = m.volume_trunk + m.volume_branches;
  return m;
}

std::vector<QsmCylinder> cylinders(const Tree& tree) {
  return cylinders_of(tree, axes_of(tree));
}

Json to_json(const Measurements& m) {
  auto maybe = [](const std::optional<double>& v) { return v ? Json(*v) : Json(nullptr); };
  Json counts = Json::object(), lengths = Json::object();
  for (std::size_t o = 0; o < m.branch_count_by_order.size(); ++o)
    counts[std::to_string(o + 1)] = m.branch_count_by_order[o];
  for (std::size_t o = 0; o < m.length_by_order.size(); ++o)
    lengths[std::to_string(o)] = m.length_by_order[o];
  return {
      {"dbh",
       {{"value", maybe(m.dbh)},
        {"residual", m.dbh_residual},
        {"points", m.dbh_points},
        {"height", m.dbh_height},
        {"buttress", maybe(m.buttress)},
        {"method",
         fmt::format("a least-squares circle fitted to the tree's points within {} of the point "
                     "of measurement, near the stem: {} above the stem's foot, or {} above the "
                     "top of a buttress reaching higher (the stem wider than its taper by {:g}% "
                     "from the foot up, widening toward the ground), moved up past a bulge",
                     kDbhSlice, kBreastHeight, kAboveButtress, 100 * kSwell)}}},
      {"height", {{"value", m.height}, {"method", "the highest point above the stem's foot"}}},
      {"crown_base",
       {{"value", maybe(m.crown_base)},
        {"method", fmt::format("the lowest branch on the stem carrying at least {:g}% of the "
                               "tree's branch length, above the foot",
                               100 * kCrownShare)}}},
      {"crown_projection_area",
       {{"value", m.crown_projection_area},
        {"method", "the convex hull, seen from above, of the points above the crown base"}}},
      {"volume",
       {{"total", m.volume_total},
        {"trunk", m.volume_trunk},
        {"branches", m.volume_branches},
        {"method", "a cylinder per skeleton edge, of the edge's radius (the stem's as trunk)"}}},
      {"branch_count_by_order",
       {{"value", counts}, {"method", "branches (axes) by order, 1 on the stem"}}},
      {"length_by_order", {{"value", lengths}, {"method", "axis length by order, 0 the stem"}}}};
}

void write_measurements_csv(const Measurements& m, const std::string& source,
                            const std::string& path) {
  auto joined = [](const auto& values) {
    std::string s;
    for (const auto& v : values) s += (s.empty() ? "" : ";") + fmt::format("{}", v);
    return s;
  };
  auto maybe = [](const std::optional<double>& v) { return v ? fmt::format("{}", *v) : ""; };
  std::string quoted = source;
  if (quoted.find_first_of(",\"\n") != std::string::npos) {
    std::string q = "\"";
    for (char ch : quoted) q += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    quoted = q + "\"";
  }
  core::write_file_atomically(
      path,
      "source,dbh,dbh_residual,dbh_height,buttress,height,crown_base,crown_projection_area,volume_"
      "total,"
      "volume_trunk,volume_branches,branch_count_by_order,length_by_order\n" +
          fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", quoted, maybe(m.dbh),
                      m.dbh_residual, m.dbh_height, maybe(m.buttress), m.height,
                      maybe(m.crown_base), m.crown_projection_area, m.volume_total, m.volume_trunk,
                      m.volume_branches, joined(m.branch_count_by_order),
                      joined(m.length_by_order)));
}

void write_qsm_csv(const std::vector<QsmCylinder>& cylinders, const std::string& path,
                   const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& to_file) {
  std::string text =
      "radius,length,start_x,start_y,start_z,axis_x,axis_y,axis_z,parent,extension,branch,"
      "branch_order,position_in_branch\n";
  for (const QsmCylinder& c : cylinders) {
    const Eigen::Vector3d s = to_file(c.start);
    Eigen::Vector3d axis = to_file(c.start + c.axis) - s;
    if (axis.norm() > 0) axis.normalize();
    text += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{}\n", c.radius, c.length, s.x(),
                        s.y(), s.z(), axis.x(), axis.y(), axis.z(), c.parent, c.extension, c.branch,
                        c.branch_order, c.position_in_branch);
  }
  core::write_file_atomically(path, text);
}

}  // namespace lsys::extract
