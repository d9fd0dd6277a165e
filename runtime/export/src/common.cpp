// Shared helpers of the exporters: see common.hpp.
#include "common.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include <fmt/format.h>

#include "lsys/core/files.hpp"
#include "lsys/core/limits.hpp"

namespace lsys::exporter::detail {

void fail(const std::string& reason) {
  throw Problem(reason);
}

void write_atomically(const std::vector<OutputFile>& files) {
  std::vector<core::AtomicFile> outputs;
  outputs.reserve(files.size());
  for (const OutputFile& f : files) {
    outputs.emplace_back(f.path);
    outputs.back().write(f.bytes);
    outputs.back().close();
  }
  for (core::AtomicFile& out : outputs) out.commit();
}

std::string read_mesh_file(const std::string& path) {
  // Only regular files (and folders, which read_file names): a material library named
  // /dev/zero must not be read up to the limit.
  std::error_code ec;
  const std::filesystem::file_status status = std::filesystem::status(path, ec);
  if (std::filesystem::exists(status) && !std::filesystem::is_regular_file(status) &&
      !std::filesystem::is_directory(status)) {
    throw core::ReadError(path, "it is not a regular file");
  }
  // A file is read whole and then decoded into arrays about as large: a quarter of the
  // memory leaves room for both and for what the caller holds.
  constexpr std::uint64_t kMemoryShare = 4;
  return core::read_file(path, core::physical_memory() / kMemoryShare, "a mesh file");
}

void facet_normal(const float* a, const float* b, const float* c, float out[3]) {
  double u[3], v[3];
  for (int i = 0; i < 3; ++i) {
    u[i] = static_cast<double>(b[i]) - a[i];
    v[i] = static_cast<double>(c[i]) - a[i];
  }
  double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  double length = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  for (int i = 0; i < 3; ++i) {
    out[i] = length > 0 && std::isfinite(length) ? static_cast<float>(n[i] / length) : 0.0f;
  }
}

std::uint8_t to_u8(float channel) {
  float c = std::clamp(channel, 0.0f, 1.0f);
  return static_cast<std::uint8_t>(std::lround(c * 255.0f));
}

namespace {

void check_finite(const std::vector<float>& values, const char* what) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      fail(fmt::format("the mesh has a non-finite {} (vertex {})", what, i / 3));
    }
  }
}

void check_sizes(const mesh::Mesh& m) {
  if (m.positions.size() % 3 != 0) {
    fail(fmt::format("the mesh has {} position floats, not a multiple of 3", m.positions.size()));
  }
  if (m.indices.size() % 3 != 0) {
    fail(fmt::format("the mesh has {} indices, not a multiple of 3", m.indices.size()));
  }
  if (!m.normals.empty() && m.normals.size() != m.positions.size()) {
    fail(fmt::format("the mesh has {} normal floats for {} position floats", m.normals.size(),
                     m.positions.size()));
  }
  if (!m.colors.empty() && m.colors.size() != m.positions.size()) {
    fail(fmt::format("the mesh has {} colour floats for {} position floats", m.colors.size(),
                     m.positions.size()));
  }
  std::size_t vertices = m.vertex_count();
  for (std::size_t i = 0; i < m.indices.size(); ++i) {
    if (m.indices[i] >= vertices) {
      fail(fmt::format("triangle {} uses vertex {} of {}", i / 3, m.indices[i], vertices));
    }
  }
}

}  // namespace

void check_read_mesh(const mesh::Mesh& m) {
  check_sizes(m);
}

mesh::Mesh prepared(const mesh::Mesh& m) {
  check_sizes(m);
  if (m.vertex_count() > 0xffffffffu) fail("the mesh has more than 2^32 - 1 vertices");
  check_finite(m.positions, "position");
  check_finite(m.normals, "normal");
  check_finite(m.colors, "colour");

  mesh::Mesh out = m;
  if (out.normals.empty()) {
    // Area-weighted: the unnormalized cross product of each triangle, summed per vertex.
    std::vector<double> sum(out.positions.size(), 0.0);
    const float* p = out.positions.data();
    for (std::size_t t = 0; t < out.indices.size(); t += 3) {
      const float* a = p + 3 * out.indices[t];
      const float* b = p + 3 * out.indices[t + 1];
      const float* c = p + 3 * out.indices[t + 2];
      double u[3], v[3];
      for (int i = 0; i < 3; ++i) {
        u[i] = static_cast<double>(b[i]) - a[i];
        v[i] = static_cast<double>(c[i]) - a[i];
      }
      double n[3] = {u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2],
                     u[0] * v[1] - u[1] * v[0]};
      for (int k = 0; k < 3; ++k) {
        for (int i = 0; i < 3; ++i) sum[3 * out.indices[t + k] + i] += n[i];
      }
    }
    out.normals.resize(sum.size());
    for (std::size_t i = 0; i < sum.size(); ++i) out.normals[i] = static_cast<float>(sum[i]);
  }
  for (std::size_t v = 0; v < out.normals.size(); v += 3) {
    float* n = out.normals.data() + v;
    double length = std::sqrt(static_cast<double>(n[0]) * n[0] + static_cast<double>(n[1]) * n[1] +
                              static_cast<double>(n[2]) * n[2]);
    if (length > 0 && std::isfinite(length)) {
      for (int i = 0; i < 3; ++i) n[i] = static_cast<float>(n[i] / length);
    } else {
      n[0] = n[1] = n[2] = 0.0f;
    }
  }
  if (out.colors.empty()) {
    out.colors.assign(out.positions.size(), 1.0f);
  } else {
    for (float& c : out.colors) c = std::clamp(c, 0.0f, 1.0f);
  }
  return out;
}

std::string_view Cursor::take(std::size_t n, const char* what) {
  if (n > remaining()) {
    fail(fmt::format("truncated: {} needs {} bytes at offset {}, the file has {} left", what, n,
                     pos_, remaining()));
  }
  std::string_view out = bytes_.substr(pos_, n);
  pos_ += n;
  return out;
}

std::uint16_t Cursor::u16(const char* what) {
  return load_u16(reinterpret_cast<const unsigned char*>(take(2, what).data()));
}

std::uint32_t Cursor::u32(const char* what) {
  return load_u32(reinterpret_cast<const unsigned char*>(take(4, what).data()));
}

float Cursor::f32(const char* what) {
  return load_f32(reinterpret_cast<const unsigned char*>(take(4, what).data()));
}

}  // namespace lsys::exporter::detail
