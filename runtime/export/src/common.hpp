// Shared by the format files: the failure type, atomic output of several files, little-endian
// byte packing, a bounds-checked byte cursor, and the mesh checks every
// writer runs first.
#pragma once

#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "lsys/mesh/mesh.hpp"

namespace lsys::exporter::detail {

// What is wrong with a mesh or a file's content, without the file name: `read` and `write`
// add the path and turn it into an ExportError.
struct Problem : std::runtime_error {
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& reason);

// One output file: its final path and its whole content.
struct OutputFile {
  std::string path;
  std::string bytes;
};

// Writes every file to a temporary beside it (core::AtomicFile), then renames them in order.
// On failure the temporaries not yet renamed are removed and core::IoError names the file.
void write_atomically(const std::vector<OutputFile>& files);

// The whole content of a mesh file or a material library: core::read_file, with a limit
// sized from the memory; core::ReadError when it cannot be read.
std::string read_mesh_file(const std::string& path);

// Checks a mesh (array sizes, index range, finite numbers) and returns the copy every writer
// writes: unit normals (area-weighted face normals where the mesh has none; a zero normal
// stays zero), colours clamped to [0, 1] (white where the mesh has none).
mesh::Mesh prepared(const mesh::Mesh& m);

// The unit normal of triangle (a, b, c), counter-clockwise; zero when it is degenerate.
void facet_normal(const float* a, const float* b, const float* c, float out[3]);

// 8-bit quantization of a colour channel in [0, 1].
std::uint8_t to_u8(float channel);

// Little-endian appends.
inline void put_u8(std::string& out, std::uint8_t v) {
  out.push_back(static_cast<char>(v));
}
inline void put_u16(std::string& out, std::uint16_t v) {
  out.push_back(static_cast<char>(v & 0xffu));
  out.push_back(static_cast<char>(v >> 8));
}
inline void put_u32(std::string& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xffu));
}
inline void put_i32(std::string& out, std::int32_t v) {
  put_u32(out, static_cast<std::uint32_t>(v));
}
inline void put_f32(std::string& out, float v) {
  std::uint32_t bits;
  std::memcpy(&bits, &v, 4);
  put_u32(out, bits);
}

// Little-endian reads from a byte range, every one checked against its end. `what` names
// the field in the error message.
class Cursor {
 public:
  explicit Cursor(std::string_view bytes, std::size_t pos = 0) : bytes_(bytes), pos_(pos) {}

  std::size_t pos() const { return pos_; }
  std::size_t remaining() const { return bytes_.size() - pos_; }

  // The next n bytes; a Problem when fewer are left.
  std::string_view take(std::size_t n, const char* what);
  std::uint8_t u8(const char* what) { return static_cast<std::uint8_t>(take(1, what)[0]); }
  std::uint16_t u16(const char* what);
  std::uint32_t u32(const char* what);
  float f32(const char* what);

 private:
  std::string_view bytes_;
  std::size_t pos_;
};

// Unaligned little-endian loads from memory already checked to hold them.
inline std::uint32_t load_u32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
inline std::uint16_t load_u16(const unsigned char* p) {
  return static_cast<std::uint16_t>(p[0] | p[1] << 8);
}
inline float load_f32(const unsigned char* p) {
  std::uint32_t bits = load_u32(p);
  float v;
  std::memcpy(&v, &bits, 4);
  return v;
}

// Checks a mesh read from a file: sizes agree and every index names a vertex.
void check_read_mesh(const mesh::Mesh& m);

}  // namespace lsys::exporter::detail
