// What foresters measure on a tree, from its extracted skeleton and the points it was
// measured from (lengths in the cloud's units, which the names take to be metres): DBH,
// height, crown base and projection area, wood volume, branches by order; and the skeleton
// as a cylinder model in TreeQSM's text layout. Each measure says how it was taken.
#pragma once

#include <cstddef>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "lsys/core/point_cloud.hpp"
#include "lsys/extractor/tree.hpp"

namespace lsys::extract {

// The height above the stem's foot of the diameter at breast height.
inline constexpr double kBreastHeight = 1.3;

struct Measurements {
  std::optional<double> dbh;          // none when the stem has too few points at breast height
  double dbh_residual = 0;            // RMS distance of the slice's points from the fitted circle
  std::size_t dbh_points = 0;         // points in the slice
  double dbh_height = kBreastHeight;  // the point of measurement, above the stem's foot
  std::optional<double> buttress;     // the top of a buttress that moved it up
  double height = 0;                  // the highest point above the foot
  std::optional<double> crown_base;   // the lowest branch that carries a share of the crown
  double crown_projection_area = 0;   // the convex hull of the crown's points seen from above
  double volume_total = 0, volume_trunk = 0, volume_branches = 0;
  std::vector<std::size_t> branch_count_by_order;  // index o - 1: branches of order o
  std::vector<double> length_by_order;             // index o: order 0 is the stem
};

// A cylinder of the model: one skeleton edge, radius the edge's (the child node's), start and
// axis in the working frame. Ids count from 1; parent 0 is the base; extension is the
// cylinder that continues this one on its branch (0: none); branch is the axis's id (1: the
// stem), position_in_branch counts from 1.
struct QsmCylinder {
  double radius = 0, length = 0;
  Eigen::Vector3d start = Eigen::Vector3d::Zero(), axis = Eigen::Vector3d::UnitZ();
  std::size_t parent = 0, extension = 0, branch = 0, position_in_branch = 0;
  int branch_order = 0;
};

Measurements measure(const Tree& tree, const core::PointCloud& cloud);
std::vector<QsmCylinder> cylinders(const Tree& tree);

// The report's "tree" object: each measure with how it was taken.
nlohmann::ordered_json to_json(const Measurements& m);

// One CSV row (after a header) of the same measures, for the tree of `source`; through a
// temporary file and a rename. Throws core::IoError.
void write_measurements_csv(const Measurements& m, const std::string& source,
                            const std::string& path);

// The cylinders as TreeQSM's text layout with a header: radius,length,start_x,start_y,
// start_z,axis_x,axis_y,axis_z,parent,extension,branch,branch_order,position_in_branch;
// `to_file` maps working-frame positions to the cloud's frame. Throws core::IoError.
void write_qsm_csv(const std::vector<QsmCylinder>& cylinders, const std::string& path,
                   const std::function<Eigen::Vector3d(const Eigen::Vector3d&)>& to_file);

}  // namespace lsys::extract
