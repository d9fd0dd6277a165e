// Point clouds as every command reads them (one reader per format): XYZ/TXT/CSV/ASC, PTS, PTX,
// PLY and LAS. The coordinates are kept as floats relative to a double-precision origin, so
// that UTM-sized offsets lose nothing (12 bytes a point), and are turned so that Z is up.
// Colours, where the file has them, take 12 bytes a point more; none where it has not.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "lsys/core/error.hpp"

namespace lsys::core {

// Which axis of the file points up. The extractor works with Z up; `Up::Y` and `Up::X` files
// are turned by a proper rotation (no mirror) on reading, and turned back on writing:
// Up::Y turns 90 degrees about x, (x, y, z) -> (x, -z, y); Up::X turns -90 degrees about y,
// (x, y, z) -> (-z, y, x).
enum class Up : std::uint8_t { X, Y, Z };

// A malformed or unsupported cloud. Messages read `path:line: what` for text formats and
// `path: point N: what` (or `path: header: what`) for binary ones.
struct CloudError : InputError {
  using InputError::InputError;
};

// The file cannot be opened or mapped (missing, a folder, no permission): `path: cannot open:
// why`. The command line reports it as an unreadable file, not as a bad cloud.
struct CloudUnreadable : CloudError {
  using CloudError::CloudError;
};

struct PointCloud {
  // File coordinates = origin + rotate_back(point). The origin is a point near the cloud, in
  // file coordinates (for LAS, its header offset unless the first point lies more than 10 km
  // from it; else the first valid point, rounded to a metre).
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Up up = Up::Z;
  std::vector<Eigen::Vector3f> points;  // Z up, relative to origin
  // One colour a point (red, green, blue in 0..1), or none: empty unless every point read has
  // one. Text (.xyz .txt .csv .asc): the columns after x y z when the first point has six
  // numbers or more; values above 1 anywhere mean the file uses 0..255. PLY: the vertex
  // properties red green blue (or r g b, diffuse_red ...), integers scaled by their type's
  // maximum, floats taken as 0..1. LAS: the RGB of point formats 2 3 5 7 8 10, 16-bit, or 8-bit
  // when none is above 255. Every value is clamped to 0..1.
  std::vector<std::array<float, 3>> rgb;
  // What the scanner says of each point besides its place and colour, kept when
  // ReadOptions::attributes asks; each is empty unless every point read has it.
  // intensity, 0..1: LAS and LAZ, the stored 16 bits over 65535; PLY, the property intensity
  // (or scalar_intensity), integers over their type's maximum, floats as they are; E57, by
  // the scan's intensityLimits (else the field's bounds); PTS, the fourth column from -2048 to
  // 2047; PTX, the fourth column as it is. Clamped to 0..1.
  std::vector<float> intensity;
  // LAS and LAZ: the return number, the number of returns and the classification as stored;
  // PLY: the properties return_number, number_of_returns and classification.
  std::vector<std::uint8_t> return_number, return_count, classification;
  std::size_t skipped = 0;  // invalid points dropped by skip_invalid
};

struct ReadOptions {
  Up up = Up::Z;
  bool skip_invalid = false;     // drop invalid points (see io::Sink::add; counted in skipped)
  std::uint64_t max_points = 0;  // an error past this many points; 0: default_max_points()
  bool colours = false;  // keep the points' colours (PointCloud::rgb); 12 bytes more a point
  // Keep their intensity, returns and classification; 7 bytes more a point.
  bool attributes = false;
};

// What fits in about a quarter of this machine's memory (a growing vector may double).
std::uint64_t default_max_points();

// Reads a cloud, choosing the format by extension (.xyz .txt .csv .asc .pts .ptx .ply .las
// .laz .e57). Throws CloudError.
PointCloud read_cloud(const std::string& path, const ReadOptions& options = {});

// Writes a cloud in its file's frame, by the extension of `path`: .xyz (x y z, and r g b in
// 0..255 when it has colours, to the micrometre), .ply (binary, double x y z, uchar red green
// blue, ushort intensity, uchar return_number, number_of_returns and classification, each
// when the cloud has it), .las (LAS 1.2, point format 0, or 2 with colours; offset the
// cloud's origin, scale 0.1 mm or the power of ten its extent needs; intensity in 16 bits,
// return 1 of 1 and class 0 unless the cloud has them, returns above 7 and classes above 31
// written as 7 and 31, all LAS 1.2 holds) or .laz (that LAS compressed). Atomic: no partial
// file is left. Throws CloudError for another extension, IoError when the file cannot be
// written.
void write_cloud(const PointCloud& c, const std::string& path);

// A point of the working frame (Z up, relative to the origin) in the file's frame, and back.
Eigen::Vector3d to_file_frame(const PointCloud& c, const Eigen::Vector3d& p);
Eigen::Vector3d from_file_frame(const PointCloud& c, const Eigen::Vector3d& file_point);

}  // namespace lsys::core
