// write_tables(): the paper's Tables 1-3 and the parameters F_ij(d, l, r, a) as CSV files.
//
//   nodes.csv          node,parent,children,x,y,z,radius,layer           (Table 1)
//   segments.csv       segment,parent,children                           (Table 2)
//   segment-nodes.csv  segment,start,end,length                          (Table 3)
//   parameters.csv     segment,hx,hy,hz,lx,ly,lz,ux,uy,uz,length,radius,attenuation,fork
//
// Names are node_name() and segment_name(); a missing parent is an empty field and children
// are separated by spaces. Positions go through `to_file`; the frame's directions through its
// linear part, rounded to 1e-12, so that they are in the file's frame too (for a Y-up cloud,
// L is then horizontal in that frame). `fork` is fork_class() of the segment's end node. Numbers
// are in shortest round-trip form. Each file is written to a temporary file beside it, then renamed
// over it (core::write_file_atomically); a failure throws core::IoError naming the file.
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "lsys/core/files.hpp"
#include "lsys/extractor/emit.hpp"

namespace lsys::extract {
namespace {

namespace fs = std::filesystem;

using ToFile = std::function<Eigen::Vector3d(const Eigen::Vector3d&)>;

std::string join_names(const std::vector<std::size_t>& indices,
                       const std::function<std::string(std::size_t)>& name) {
  std::string s;
  for (std::size_t i : indices) s += (s.empty() ? "" : " ") + name(i);
  return s;
}

std::string node_table(const Tree& tree, const ToFile& to_file) {
  std::string out = "node,parent,children,x,y,z,radius,layer\n";
  auto name = [&](std::size_t i) { return node_name(tree.nodes[i]); };
  for (const TopoNode& n : tree.nodes) {
    const core::SkeletonNode& s = tree.skeleton[n.skeleton];
    const Eigen::Vector3d p = to_file(s.position);
    fmt::format_to(std::back_inserter(out), "{},{},{},{},{},{},{},{}\n", node_name(n),
                   n.parent < 0 ? "" : name(static_cast<std::size_t>(n.parent)),
                   join_names(n.children, name), p.x(), p.y(), p.z(), s.radius, n.layer);
  }
  return out;
}

std::string segment_table(const Tree& tree) {
  std::string out = "segment,parent,children\n";
  auto name = [&](std::size_t i) { return segment_name(tree.segments[i]); };
  for (const Segment& s : tree.segments)
    fmt::format_to(std::back_inserter(out), "{},{},{}\n", segment_name(s),
                   s.parent < 0 ? "" : name(static_cast<std::size_t>(s.parent)),
                   join_names(s.children, name));
  return out;
}

std::string segment_node_table(const Tree& tree) {
  std::string out = "segment,start,end,length\n";
  for (const Segment& s : tree.segments)
    fmt::format_to(std::back_inserter(out), "{},{},{},{}\n", segment_name(s),
                   node_name(tree.nodes[s.start]), node_name(tree.nodes[s.end]), s.length);
  return out;
}

// A direction through the linear part of to_file, scaled up first so that a large offset
// in to_file costs no precision, and rounded to 1e-12 to drop what it still costs.
Eigen::Vector3d direction_to_file(const ToFile& to_file, const Eigen::Vector3d& v) {
  constexpr double kScale = 1 << 20;
  const Eigen::Vector3d d = (to_file(kScale * v) - to_file(Eigen::Vector3d::Zero())) / kScale;
  auto round = [](double x) { return std::round(x * 1e12) / 1e12 + 0.0; };
  return {round(d.x()), round(d.y()), round(d.z())};
}

std::string parameter_table(const Tree& tree, const ToFile& to_file) {
  std::string out = "segment,hx,hy,hz,lx,ly,lz,ux,uy,uz,length,radius,attenuation,fork\n";
  for (const Segment& s : tree.segments) {
    out += segment_name(s);
    for (int c = 0; c < 3; ++c) {
      const Eigen::Vector3d d = direction_to_file(to_file, s.frame.col(c));
      fmt::format_to(std::back_inserter(out), ",{},{},{}", d.x(), d.y(), d.z());
    }
    fmt::format_to(std::back_inserter(out), ",{},{},{},{}\n", s.length, s.radius, s.attenuation,
                   fork_class(tree.nodes[s.end].children.size()));
  }
  return out;
}

}  // namespace

void write_tables(const Tree& tree, const std::string& dir, const ToFile& to_file) {
  const fs::path folder(dir);
  std::error_code ec;
  fs::create_directories(folder, ec);
  if (ec) {
    throw core::IoError(
        fmt::format("cannot write '{}': cannot make the folder: {}", dir, ec.message()));
  }
  core::write_file_atomically((folder / "nodes.csv").string(), node_table(tree, to_file));
  core::write_file_atomically((folder / "segments.csv").string(), segment_table(tree));
  core::write_file_atomically((folder / "segment-nodes.csv").string(), segment_node_table(tree));
  core::write_file_atomically((folder / "parameters.csv").string(), parameter_table(tree, to_file));
}

}  // namespace lsys::extract
