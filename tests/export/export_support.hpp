// Shared by the exporter tests: test meshes, file helpers and comparisons.
#pragma once

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <nlohmann/json.hpp>

#include "lsys/export/export.hpp"

namespace fs = std::filesystem;
using lsys::exporter::ExportError;
using lsys::exporter::Format;
using lsys::mesh::Mesh;

namespace lsys::test::exporting {

constexpr float kExact = 1e-6f;                  // text and binary floats round-trip
constexpr float kEightBit = 0.5f / 255 + 1e-6f;  // colours quantized to 8 bits

const std::vector<Format> kFormats = {Format::Obj, Format::Ply, Format::Stl, Format::Glb,
                                      Format::Gltf};

inline const char* extension(Format f) {
  switch (f) {
    case Format::Obj: return ".obj";
    case Format::Ply: return ".ply";
    case Format::Stl: return ".stl";
    case Format::Glb: return ".glb";
    case Format::Gltf: return ".gltf";
  }
  return "";
}

// An empty folder of this test run's own under
// temp_directory_path()/lsys-export-test-<pid>, removed with its content at the end of the
// test case (and the run's folder with it when it is the last).
struct Scratch {
  explicit Scratch(const std::string& name) : path(root() / name) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Scratch() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
    fs::remove(root(), ignored);  // only when empty
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;

  static fs::path root() {
    return fs::temp_directory_path() / ("lsys-export-test-" + std::to_string(::getpid()));
  }

  fs::path path;
};

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void spit(const fs::path& p, const std::string& bytes) {
  std::ofstream out(p, std::ios::binary | std::ios::trunc);
  out << bytes;
}

inline std::set<std::string> listing(const fs::path& d) {
  std::set<std::string> names;
  for (const auto& e : fs::directory_iterator(d)) names.insert(e.path().filename().string());
  return names;
}

inline void cross(const float* a, const float* b, const float* c, double n[3]) {
  double u[3], v[3];
  for (int i = 0; i < 3; ++i) {
    u[i] = double{b[i]} - a[i];
    v[i] = double{c[i]} - a[i];
  }
  n[0] = u[1] * v[2] - u[2] * v[1];
  n[1] = u[2] * v[0] - u[0] * v[2];
  n[2] = u[0] * v[1] - u[1] * v[0];
}

// The unit geometric normal of triangle t.
inline std::vector<float> geometric_normal(const Mesh& m, std::size_t t) {
  const float* p = m.positions.data();
  double n[3];
  cross(p + 3 * m.indices[3 * t], p + 3 * m.indices[3 * t + 1], p + 3 * m.indices[3 * t + 2], n);
  double l = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
  return {static_cast<float>(n[0] / l), static_cast<float>(n[1] / l), static_cast<float>(n[2] / l)};
}

// Every triangle faces away from the centroid of the mesh (valid for convex meshes).
inline bool faces_outward(const Mesh& m) {
  double centre[3] = {0, 0, 0};
  for (std::size_t v = 0; v < m.vertex_count(); ++v) {
    for (int i = 0; i < 3; ++i) centre[i] += m.positions[3 * v + i] / double(m.vertex_count());
  }
  for (std::size_t t = 0; t < m.triangle_count(); ++t) {
    std::vector<float> n = geometric_normal(m, t);
    double d = 0;
    for (int i = 0; i < 3; ++i) d += n[i] * (m.positions[3 * m.indices[3 * t] + i] - centre[i]);
    if (d <= 0) return false;
  }
  return true;
}

// A tetrahedron with shared vertices and a colour of its own at each vertex. Each vertex is
// the first corner of exactly one triangle (the faces are rotated so), which is what lets
// OBJ, whose colours are per triangle (the colour of its first vertex), keep all four.
inline Mesh tetrahedron() {
  Mesh m;
  m.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
  double centre[3] = {0.25, 0.25, 0.25};
  for (std::size_t v = 0; v < 4; ++v) {
    double d[3], l = 0;
    for (int i = 0; i < 3; ++i) {
      d[i] = m.positions[3 * v + i] - centre[i];
      l += d[i] * d[i];
    }
    for (int i = 0; i < 3; ++i) m.normals.push_back(static_cast<float>(d[i] / std::sqrt(l)));
  }
  m.colors = {1, 0, 0, 0, 1, 0, 0, 0, 1, 0.25f, 0.5f, 0.75f};
  m.indices = {0, 2, 1, 1, 3, 0, 2, 0, 3, 3, 1, 2};
  return m;
}

// An axis-aligned cube off the origin: 6 faces of 4 vertices with the face's normal and a
// colour per face, 12 triangles.
inline Mesh cube() {
  Mesh m;
  const float centre[3] = {0.5f, -1.25f, 2.0f};
  const float half = 0.75f;
  for (int axis = 0; axis < 3; ++axis) {
    for (int sign : {1, -1}) {
      float n[3] = {0, 0, 0}, u[3] = {0, 0, 0}, v[3] = {0, 0, 0};
      n[axis] = static_cast<float>(sign);
      // u x v = n: (e[a+1], e[a+2]) for +, swapped for -.
      (sign > 0 ? u : v)[(axis + 1) % 3] = 1;
      (sign > 0 ? v : u)[(axis + 2) % 3] = 1;
      auto base = static_cast<std::uint32_t>(m.vertex_count());
      const float corners[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
      for (const auto& c : corners) {
        for (int i = 0; i < 3; ++i) {
          m.positions.push_back(centre[i] + half * (n[i] + c[0] * u[i] + c[1] * v[i]));
          m.normals.push_back(n[i]);
        }
        m.colors.push_back(static_cast<float>(axis + 1) / 4);
        m.colors.push_back(sign > 0 ? 0.8f : 0.2f);
        m.colors.push_back(0.5f);
      }
      for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) m.indices.push_back(base + i);
    }
  }
  return m;
}

// The largest difference between two float arrays of equal size (infinity when the sizes
// differ).
inline float max_difference(const std::vector<float>& a, const std::vector<float>& b) {
  if (a.size() != b.size()) return INFINITY;
  float d = 0;
  for (std::size_t i = 0; i < a.size(); ++i) d = std::max(d, std::abs(a[i] - b[i]));
  return d;
}

// `got` is `want` as written in format f: everything equal; colours to 8 bits where the
// format stores 8 bits; STL as one triangle of three new vertices per triangle.
inline void check_round_trip(const Mesh& want, const Mesh& got, Format f) {
  if (f == Format::Stl) {
    REQUIRE(got.triangle_count() == want.triangle_count());
    REQUIRE(got.vertex_count() == 3 * want.triangle_count());
    std::vector<float> positions, normals;
    std::vector<std::uint32_t> indices;
    for (std::size_t t = 0; t < want.triangle_count(); ++t) {
      std::vector<float> n = geometric_normal(want, t);
      for (int k = 0; k < 3; ++k) {
        const float* p = want.positions.data() + 3 * want.indices[3 * t + k];
        positions.insert(positions.end(), p, p + 3);
        normals.insert(normals.end(), n.begin(), n.end());
        indices.push_back(static_cast<std::uint32_t>(3 * t + k));
      }
    }
    CHECK(max_difference(got.positions, positions) <= kExact);
    CHECK(max_difference(got.normals, normals) <= kExact);
    CHECK(got.indices == indices);
    CHECK(got.colors.empty());
    return;
  }
  CHECK(max_difference(got.positions, want.positions) <= kExact);
  CHECK(max_difference(got.normals, want.normals) <= kExact);
  CHECK(got.indices == want.indices);
  bool eight_bit = f == Format::Obj || f == Format::Ply;
  CHECK(max_difference(got.colors, want.colors) <= (eight_bit ? kEightBit : kExact));
}

inline std::uint32_t u32_at(const std::string& bytes, std::size_t offset) {
  std::uint32_t v = 0;
  for (int i = 0; i < 4; ++i) {
    v |= std::uint32_t{static_cast<unsigned char>(bytes[offset + i])} << (8 * i);
  }
  return v;
}

inline float f32_at(const std::string& bytes, std::size_t offset) {
  std::uint32_t bits = u32_at(bytes, offset);
  float v;
  std::memcpy(&v, &bits, 4);
  return v;
}

// The message of the ExportError (a malformed file or mesh) or lsys::core::IoError (a file that
// cannot be read or written) `read` throws, or "" when it throws nothing; any other exception
// fails the test.
inline std::string read_error(const fs::path& p, Format f) {
  try {
    lsys::exporter::read(p.string(), f);
  } catch (const ExportError& e) {
    return e.what();
  } catch (const lsys::core::IoError& e) {
    return e.what();
  }
  return "";
}

inline std::string write_error(const Mesh& m, const fs::path& p, Format f) {
  try {
    lsys::exporter::write(m, p.string(), f);
  } catch (const ExportError& e) {
    return e.what();
  } catch (const lsys::core::IoError& e) {
    return e.what();
  }
  return "";
}

}  // namespace lsys::test::exporting
