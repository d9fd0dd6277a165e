// What the cloud readers share: the file mapped into memory, the sink that turns file points
// into the working frame, number parsing, and one reader per format (text.cpp: XYZ, PTS,
// PTX; ply.cpp; las.cpp and laz.cpp; e57.cpp). Points in binary messages are counted from 1.
#pragma once

#include <algorithm>
#include <array>
#include <charconv>
#include <cstddef>
#include <string>
#include <string_view>
#include <system_error>

#include <Eigen/Core>

#include "lsys/core/point_cloud.hpp"

namespace lsys::core::io {

[[noreturn]] void fail(const std::string& message);

// A read-only view of a whole file. The pages a reader has passed are handed back to the
// system as it goes, so that reading costs the points and a window of the file, not the file.
class MappedFile {
 public:
  explicit MappedFile(const std::string& path);
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  ~MappedFile();

  const std::string& path() const { return path_; }
  std::string_view bytes() const { return {data_, size_}; }
  // The reader is past `offset` and will not come back (if it does, the pages are read again).
  void passed(std::size_t offset) {
    if (offset >= released_ + kWindow) release(offset);
  }

 private:
  static constexpr std::size_t kWindow = std::size_t{32} << 20;
  void release(std::size_t offset);

  std::string path_;
  const char* data_ = nullptr;
  std::size_t size_ = 0;
  std::size_t released_ = 0;
};

// `p` rounded to a metre, the origin of a cloud that has no other.
Eigen::Vector3d nearest_metre(const Eigen::Vector3d& p);

// A point's attributes besides its place and colour (PointCloud::intensity ...); a negative
// value: it has none.
struct PointAttributes {
  float intensity = -1;
  int return_number = -1, return_count = -1, classification = -1;
};

// Collects the points: fixes the origin (the first point rounded to a metre unless given one),
// subtracts it and turns the result so that the file's up axis is +Z; and their colours.
class Sink {
 public:
  using Rgb = std::array<float, 3>;
  using Attributes = PointAttributes;

  explicit Sink(const ReadOptions& options);

  void set_origin(const Eigen::Vector3d& origin);
  void reserve(std::size_t points) {
    cloud_.points.reserve(std::min<std::uint64_t>(points, max_points_));
  }
  // Adds a point in file coordinates. A point with a coordinate that is not finite, or that
  // lies more than kMaxReach from the origin (where a float keeps no precision), is invalid:
  // then, unless invalid points are skipped, it returns what is wrong and the caller reports
  // where. Past ReadOptions::max_points every valid point is refused. Otherwise nullptr.
  const char* add(const Eigen::Vector3d& p) { return add(p, nullptr); }
  // The same with the point's colour, or nullptr when it has none, and its other attributes.
  // The cloud keeps colours, and each attribute, while every point added has it: a point
  // without drops it for all.
  const char* add(const Eigen::Vector3d& p, const Rgb* rgb, const Attributes& a = {});
  static constexpr double kMaxReach = 1e7;
  // The largest colour value added (0 when there are none).
  float top_colour() const;
  // Divides every colour by `full_scale`, then clamps it to 0..1.
  void scale_colours(float full_scale);
  PointCloud take() { return std::move(cloud_); }

 private:
  void keep_colour(const Rgb* rgb);
  void keep_attributes(const Attributes& a);

  PointCloud cloud_;
  bool skip_invalid_;
  std::uint64_t max_points_;
  std::string too_many_;
  bool has_origin_ = false;
  bool colours_;  // asked for, until a point comes without one
  // Each attribute: asked for, until a point comes without it.
  bool intensity_, return_number_, return_count_, classification_;
};

// The number at the start of [first, last) (a leading '+' allowed; out-of-range values become
// infinite or zero as strtod makes them); where it ends, or nullptr when there is none.
const char* parse_number_slow(const char* first, const char* last, double& value);
inline const char* parse_number(const char* first, const char* last, double& value) {
  if (first != last && *first == '+') {
    ++first;
    if (first != last && *first == '-') return nullptr;
  }
  auto [end, ec] = std::from_chars(first, last, value);
  if (ec == std::errc()) return end;
  if (ec == std::errc::result_out_of_range) return parse_number_slow(first, end, value);
  return nullptr;
}

void read_xyz(MappedFile& file, Sink& sink);
void read_pts(MappedFile& file, Sink& sink);
void read_ptx(MappedFile& file, Sink& sink);
void read_ply(MappedFile& file, Sink& sink);
void read_las(MappedFile& file, Sink& sink);
void read_e57(MappedFile& file, Sink& sink);

}  // namespace lsys::core::io
