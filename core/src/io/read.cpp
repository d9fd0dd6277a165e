// read_cloud: the format chosen by extension, the file mapped into memory, the points gathered
// relative to an origin and turned Z up; and the frame conversions.
#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

#include "lsys/core/limits.hpp"
#include "readers.hpp"

namespace lsys::core {
namespace io {

void fail(const std::string& message) {
  throw CloudError(message);
}

MappedFile::MappedFile(const std::string& path) : path_(path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw CloudUnreadable(fmt::format("{}: cannot open: {}", path, std::strerror(errno)));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw CloudUnreadable(fmt::format("{}: cannot open: not a regular file", path));
  }
  size_ = static_cast<std::size_t>(st.st_size);
  if (size_ > 0) {
    void* m = ::mmap(nullptr, size_, PROT_READ, MAP_PRIVATE, fd, 0);
    int error = errno;
    ::close(fd);
    if (m == MAP_FAILED)
      throw CloudUnreadable(fmt::format("{}: cannot open: {}", path, std::strerror(error)));
    ::madvise(m, size_, MADV_SEQUENTIAL);
    data_ = static_cast<const char*>(m);
  } else {
    ::close(fd);
  }
}

MappedFile::~MappedFile() {
  if (data_ != nullptr) ::munmap(const_cast<char*>(data_), size_);
}

void MappedFile::release(std::size_t offset) {
  const auto page = static_cast<std::size_t>(::sysconf(_SC_PAGESIZE));
  std::size_t end = std::min(offset, size_) / page * page;
  if (end <= released_) return;
  ::madvise(const_cast<char*>(data_) + released_, end - released_, MADV_DONTNEED);
  released_ = end;
}

const char* parse_number_slow(const char* first, const char* last, double& value) {
  std::string token(first, last);
  value = std::strtod(token.c_str(), nullptr);
  return last;
}

Eigen::Vector3d nearest_metre(const Eigen::Vector3d& p) {
  auto round = [](double v) { return std::round(v) + 0.0; };  // + 0.0: no -0
  return {round(p.x()), round(p.y()), round(p.z())};
}

Sink::Sink(const ReadOptions& options)
    : skip_invalid_(options.skip_invalid),
      max_points_(options.max_points ? options.max_points : default_max_points()),
      too_many_(fmt::format("more than {} points, the limit{}", max_points_,
                            options.max_points ? "" : " sized to this machine's memory")) {
  cloud_.up = options.up;
  colours_ = options.colours;
  intensity_ = return_number_ = return_count_ = classification_ = options.attributes;
}

void Sink::set_origin(const Eigen::Vector3d& origin) {
  cloud_.origin = origin;
  has_origin_ = true;
}

const char* Sink::add(const Eigen::Vector3d& p, const Rgb* rgb, const Attributes& a) {
  const char* why = nullptr;
  if (!p.allFinite()) {
    why = "coordinate is not finite";
  } else {
    if (!has_origin_) set_origin(nearest_metre(p));
    if ((p - cloud_.origin).lpNorm<Eigen::Infinity>() > kMaxReach)
      why =
          "coordinate lies more than 1e7 from the cloud's origin (the first point, or the LAS "
          "offset)";
  }
  if (why == nullptr) {
    if (cloud_.points.size() >= max_points_) return too_many_.c_str();
    cloud_.points.push_back(from_file_frame(cloud_, p).cast<float>());
    keep_colour(rgb);
    keep_attributes(a);
  } else if (skip_invalid_) {
    ++cloud_.skipped;
    why = nullptr;
  }
  return why;
}

namespace {

// Appends the point's value to the column while `keep` holds; the first point without one
// (`has` false) empties the column and ends it.
template <class T>
void keep_column(bool& keep, std::vector<T>& column, bool has, const T& value,
                 std::size_t capacity) {
  if (!keep) return;
  if (!has) {
    keep = false;
    std::vector<T>().swap(column);
    return;
  }
  if (column.empty()) column.reserve(capacity);
  column.push_back(value);
}

std::uint8_t byte_of(int v) {
  return static_cast<std::uint8_t>(v);
}

}  // namespace

void Sink::keep_colour(const Rgb* rgb) {
  keep_column(colours_, cloud_.rgb, rgb != nullptr, rgb ? *rgb : Rgb{}, cloud_.points.capacity());
}

void Sink::keep_attributes(const Attributes& a) {
  const std::size_t n = cloud_.points.capacity();
  keep_column(intensity_, cloud_.intensity, a.intensity >= 0, std::min(a.intensity, 1.0f), n);
  keep_column(return_number_, cloud_.return_number, a.return_number >= 0, byte_of(a.return_number),
              n);
  keep_column(return_count_, cloud_.return_count, a.return_count >= 0, byte_of(a.return_count), n);
  keep_column(classification_, cloud_.classification, a.classification >= 0,
              byte_of(a.classification), n);
}

float Sink::top_colour() const {
  float top = 0;
  for (const Rgb& c : cloud_.rgb) top = std::max({top, c[0], c[1], c[2]});
  return top;
}

void Sink::scale_colours(float full_scale) {
  for (Rgb& c : cloud_.rgb) {
    for (float& v : c) v = std::clamp(v / full_scale, 0.0f, 1.0f);
  }
}

}  // namespace io

namespace {

std::string lowercase(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

}  // namespace

std::uint64_t default_max_points() {
  return items_in_memory(4, sizeof(Eigen::Vector3f));
}

PointCloud read_cloud(const std::string& path, const ReadOptions& options) {
  const std::string ext = lowercase(std::filesystem::path(path).extension().string());
  void (*reader)(io::MappedFile&, io::Sink&) = nullptr;
  if (ext == ".xyz" || ext == ".txt" || ext == ".csv" || ext == ".asc") {
    reader = io::read_xyz;
  } else if (ext == ".pts") {
    reader = io::read_pts;
  } else if (ext == ".ptx") {
    reader = io::read_ptx;
  } else if (ext == ".ply") {
    reader = io::read_ply;
  } else if (ext == ".las" || ext == ".laz") {
    reader = io::read_las;
  } else if (ext == ".e57") {
    reader = io::read_e57;
  } else {
    io::fail(fmt::format(
        "{}: unknown point cloud extension '{}'; supported: .xyz .txt .csv .asc (x y z text), "
        ".pts, .ptx, .ply, .las, .laz, .e57",
        path, ext));
  }
  io::Sink sink(options);
  {
    io::MappedFile file(path);
    reader(file, sink);
  }
  PointCloud cloud = sink.take();
  if (cloud.points.capacity() - cloud.points.size() > cloud.points.size() / 4) {
    cloud.points.shrink_to_fit();
    cloud.rgb.shrink_to_fit();
    cloud.intensity.shrink_to_fit();
    cloud.return_number.shrink_to_fit();
    cloud.return_count.shrink_to_fit();
    cloud.classification.shrink_to_fit();
  }
  return cloud;
}

// The turns: Up::Y is 90 degrees about x, (x, y, z) -> (x, -z, y); Up::X is -90 degrees about
// y, (x, y, z) -> (-z, y, x).
Eigen::Vector3d to_file_frame(const PointCloud& c, const Eigen::Vector3d& p) {
  switch (c.up) {
    case Up::X: return c.origin + Eigen::Vector3d(p.z(), p.y(), -p.x());
    case Up::Y: return c.origin + Eigen::Vector3d(p.x(), p.z(), -p.y());
    case Up::Z: break;
  }
  return c.origin + p;
}

Eigen::Vector3d from_file_frame(const PointCloud& c, const Eigen::Vector3d& file_point) {
  const Eigen::Vector3d d = file_point - c.origin;
  switch (c.up) {
    case Up::X: return {-d.z(), d.y(), d.x()};
    case Up::Y: return {d.x(), -d.z(), d.y()};
    case Up::Z: break;
  }
  return d;
}

}  // namespace lsys::core
