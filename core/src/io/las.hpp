// What the LAS and LAZ readers (las.cpp, laz.cpp) and writers (write.cpp, laz_write.cpp)
// share: the public header block, little-endian fields, and the points' records handed to
// the sink.
#pragma once

#include <algorithm>
#include <array>
#include <bit>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>

#include <Eigen/Core>

#include "readers.hpp"

namespace lsys::core::io {

inline std::uint64_t uint_at(const unsigned char* b, int bytes) {
  std::uint64_t v = 0;
  for (int i = bytes - 1; i >= 0; --i) v = v << 8 | b[i];
  return v;
}

inline double double_at(const unsigned char* b) {
  std::uint64_t bits = uint_at(b, 8);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

inline std::int32_t int32_at(const unsigned char* b) {
  return static_cast<std::int32_t>(static_cast<std::uint32_t>(uint_at(b, 4)));
}

// Appends v in little-endian order.
template <class T>
void put_le(std::string& b, T v) {
  std::array<char, sizeof(T)> bytes = std::bit_cast<std::array<char, sizeof(T)>>(v);
  if constexpr (std::endian::native == std::endian::big) std::reverse(bytes.begin(), bytes.end());
  b.append(bytes.data(), bytes.size());
}

// What the public header block says about the points.
struct LasHeader {
  unsigned minor = 0;
  unsigned format = 0;
  bool compressed = false;  // LAZ: the format byte's top bit
  std::size_t header_size = 0;
  std::size_t record = 0;   // bytes a point
  std::uint64_t start = 0;  // offset of the first point
  std::uint64_t count = 0;
  Eigen::Vector3d scale, offset;
};

// The version, the point data's offset, format, record size and count, the scales and
// offsets. Throws CloudError (`path: header: what`) where the header is not one.
LasHeader read_header(std::string_view bytes, const std::string& path);

// Hands the sink its origin and room for the points, from the first point's record.
void start_points(const LasHeader& h, const unsigned char* first, Sink& sink);

// Adds the point of record `rec`, the n-th (from 0), to the sink; throws `path: point N: why`
// where the sink refuses it.
void add_record(const LasHeader& h, const unsigned char* rec, std::uint64_t n,
                const std::string& path, Sink& sink);

// The colours' full scale, once every point is in.
void finish_points(Sink& sink);

// The LAZ points of a file whose header says they are compressed (laz.cpp).
void read_laz(MappedFile& file, const LasHeader& h, Sink& sink);

}  // namespace lsys::core::io
