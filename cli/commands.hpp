// The subcommands: each parses nothing and holds no logic of its own beyond composing
// library calls; main.cpp declares their flags.
#pragma once

#include <string>
#include <vector>

#include "common.hpp"
#include "lsys/core/point_cloud.hpp"
#include "lsys/extractor/emit.hpp"
#include "lsys/extractor/skeletonize.hpp"
#include "lsys/mesh/mesh.hpp"
#include "lsys/scan/scan.hpp"
#include "lsys/skeleton/skeleton.hpp"
#include "lsys/turtle/geometry.hpp"

namespace lsys::cli {

struct DeriveCommand {
  std::string file;
  DeriveArgs derive;
  std::string format = "text";
  bool stats = false;
  bool interpret = false;
};
int run_derive(const DeriveCommand& c);
int run_check(const std::vector<std::string>& files);
int run_fmt(const std::string& file, bool in_place, bool check_only);

// Options of the subcommands that make geometry from a .lsys file.
struct GeometryArgs {
  DeriveArgs derive;
  bool frustums = false;  // --frustums
  bool tubes = false;     // --tubes, the default, accepted for symmetry
  int tube_sides = 8;
  double width_scale = 1;
  std::uint64_t max_triangles = 0;  // 0: mesh::default_max_triangles()
};

// The derived, interpreted string of `p` after `steps` steps, read by the turtle.
geom::Geometry geometry_of(const ir::Program& p, const GeometryArgs& g, std::uint32_t steps);
mesh::Options mesh_options(const GeometryArgs& g);

struct MeshCommand {
  std::string file, output;
  GeometryArgs geometry;
};
int run_mesh(const MeshCommand& c);

struct RenderCommand {
  std::vector<std::string> inputs;  // one or two: .lsys files or point clouds
  std::string output;
  GeometryArgs geometry;
  std::string size = "800x800";
  std::string view = "front";
  std::optional<double> azimuth, elevation;
  bool perspective = false;
  std::string background = "1,1,1";
  int supersample = 2;
  bool steps = false;       // a contact sheet of every derivation step
  bool same_scale = false;  // its panels framed alike
  core::Up up = core::Up::Z;  // of the point clouds drawn
};
int run_render(const RenderCommand& c);

struct ScanCommand {
  std::string file, output, truth;
  GeometryArgs geometry;
  scan::ScanOptions options;
  scan::FoliageOptions foliage;
};
int run_scan(const ScanCommand& c);

struct CompareCommand {
  std::string truth, other;
  double tolerance = 0.02;
  double min_diameter = 0;
  skeleton::Radii radii = skeleton::Radii::Segment;
};
int run_compare(const CompareCommand& c);

struct ExtractCommand {
  std::string cloud, output, tables, skeleton, report;
  extract::Mode mode = extract::Mode::Compact;
  core::ReadOptions read;
  extract::Options options;
};
int run_extract(const ExtractCommand& c);

int run_demo(const std::string& output);

}  // namespace lsys::cli
