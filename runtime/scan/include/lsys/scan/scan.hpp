// A virtual terrestrial laser scanner: stations around a mesh sweep panoramas of rays
// (Embree, first return only), with range noise, drop-out and mixed pixels; and the truth
// skeleton of the turtle geometry the mesh was made from, to score skeleton extraction.
//
// Stations (documented choice): `stations` scanners on a horizontal circle around the
// centre of the mesh's bounding box, station k at azimuth -90° + 360° k / stations (station
// 0 on the -Y side, the turtle's "front" view), at height min z + min(1.5, height / 2), so
// at the usual 1.5 m tripod height for trees taller than 3 m and at mid height otherwise.
// The circle's radius is `distance`, or when 0: 2.5 × the horizontal radius (half the
// diagonal of the box's XY extent, so every station is outside the box) + height / 2.
//
// Each station sweeps a regular azimuth × elevation grid with `angular_step_deg` spacing,
// limited to the directions that can hit the bounding box: rows are elevations from the
// lowest to the highest, columns azimuths; ray index = row × columns + column.
//
// Random draws of a ray (drop-out, noise, mixed pixel) come from a splitmix64 stream keyed
// by (seed, station, ray index), and rows are traced into per-row buffers concatenated in
// row order: the cloud is identical for any thread count.
//
// Wood and leaves are two meshes of one scene: each point is labelled by what its ray hit
// first, and keeps that label when noise or a mixed pixel moves it along the ray.
#pragma once

#include "lsys/core/error.hpp"
#include "lsys/core/skeleton.hpp"

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lsys/mesh/mesh.hpp"
#include "lsys/turtle/geometry.hpp"

namespace lsys::scan {

struct ScanOptions {
  int stations = 3;                // 1 to 255
  double distance = 0;             // station circle radius; 0: see the top of this file
  double angular_step_deg = 0.05;  // spacing of rays in azimuth and in elevation, > 0
  double noise_sigma = 0;          // Gaussian range noise along the ray, metres
  double dropout = 0;              // probability that a return is lost, in [0, 1]
  // At silhouettes (a hit whose grid neighbour, up, down, left or right, lies more than
  // kMixedPixelJump × its range farther), the point moves along its ray to a uniformly
  // random range between the hit and the farthest such neighbour's surface (the beam
  // straddles both). Neighbours that miss (sky behind the edge) give no mixing.
  bool mixed_pixels = false;
  std::uint64_t seed = 0;
  std::uint64_t max_points = 0;  // a ScanError past it; 0: default_max_points()
  unsigned threads = 0;          // 0: std::thread::hardware_concurrency()
};

// A range jump between neighbouring rays, relative to the range, that marks a silhouette.
inline constexpr double kMixedPixelJump = 0.05;

struct RayStats {
  std::uint64_t rays = 0;  // rays traced (neighbour rows retraced for mixed pixels too)
  double seconds = 0;      // wall time of the tracing (not of building the scene)
  unsigned threads = 0;    // worker threads used
};

struct Cloud {
  std::vector<float> xyz;                // x y z per point
  std::vector<std::uint32_t> station;    // the station of each point
  std::vector<std::uint8_t> leaf;        // 1 where the ray first hit a leaf, 0 wood
  std::vector<Eigen::Vector3d> origins;  // the position of each station
  RayStats stats;

  std::size_t size() const { return station.size(); }
};

// Bad options, an empty mesh, a limit passed (a file that cannot be written is core::IoError).
struct ScanError : core::InputError {
  using core::InputError::InputError;
};

// What fits in about half of this machine's memory, with room for writing it.
std::uint64_t default_max_points();

// The station positions scan() uses for this mesh and these options; a scan of wood and
// leaves places them as for the two meshes in one.
std::vector<Eigen::Vector3d> station_positions(const mesh::Mesh& m, const ScanOptions& o);

// A scan of wood and leaves, each point labelled by the mesh its ray hit first. Either mesh
// may have no triangles, not both (a ScanError).
Cloud scan(const mesh::Mesh& wood, const mesh::Mesh& leaves, const ScanOptions& o);
// A scan of one mesh, all of it wood.
Cloud scan(const mesh::Mesh& m, const ScanOptions& o);

// Leaf clutter for a scan: the grammar's own leaves (its polygons), none, or synthetic
// leaves, quads of leaf_size, leaves_per_twig of them around every segment thinner than
// twig_radius. Deterministic for a seed. The true skeleton ignores leaves.
enum class Foliage { Grammar, None, Synthetic };
struct FoliageOptions {
  Foliage mode = Foliage::Grammar;
  double twig_radius = 0.01;
  double leaf_size = 0.06;
  int leaves_per_twig = 6;
  std::uint64_t seed = 0;
};
geom::Geometry with_foliage(const geom::Geometry& g, const FoliageOptions& o);

// Binary little-endian PLY (float x y z, uchar station, uchar leaf) for ".ply", text
// "x y z station leaf" lines for ".xyz"; through a temporary file and a rename
// (core::write_atomically).
void write_cloud(const Cloud& c, const std::string& path);

// The true skeleton (turtle::skeleton_of) as CSV "node_id,parent_id,x,y,z,radius" with a
// header, parent empty for roots; through a temporary file and a rename
// (core::write_atomically).
void write_truth_csv(const core::Skeleton& truth, const std::string& path);

}  // namespace lsys::scan
