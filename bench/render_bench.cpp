// Rendering time: a grid of 16 x 16 UV spheres (about 1 M triangles) at 1024 x 1024 with the
// default supersampling, in the iso view, and a cloud of 1 M points; the target is under 2 s
// for the mesh.
//
// Usage: render_bench [--size N] [--runs N] [--out DIR]  (DIR: also write the images as PNG)
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "honda.hpp"
#include "lsys/render/render.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// `grid` x `grid` spheres of `slices` x `stacks` quads in the XY plane, coloured by place.
lsys::mesh::Mesh spheres(int grid, int slices, int stacks) {
  lsys::mesh::Mesh m;
  const double pi = std::numbers::pi;
  std::size_t per = static_cast<std::size_t>(slices + 1) * (stacks + 1);
  m.positions.reserve(per * grid * grid * 3);
  m.normals.reserve(per * grid * grid * 3);
  m.colors.reserve(per * grid * grid * 3);
  m.indices.reserve(static_cast<std::size_t>(slices) * stacks * 6 * grid * grid);
  for (int gy = 0; gy < grid; ++gy) {
    for (int gx = 0; gx < grid; ++gx) {
      auto base = static_cast<std::uint32_t>(m.vertex_count());
      float cx = 2.5f * static_cast<float>(gx), cy = 2.5f * static_cast<float>(gy);
      float r = static_cast<float>(gx) / static_cast<float>(grid - 1);
      float g = static_cast<float>(gy) / static_cast<float>(grid - 1);
      for (int j = 0; j <= stacks; ++j) {
        double theta = pi * j / stacks;  // from the north pole
        for (int i = 0; i <= slices; ++i) {
          double phi = 2 * pi * i / slices;
          float nx = static_cast<float>(std::sin(theta) * std::cos(phi));
          float ny = static_cast<float>(std::sin(theta) * std::sin(phi));
          float nz = static_cast<float>(std::cos(theta));
          m.positions.insert(m.positions.end(), {cx + nx, cy + ny, 1 + nz});
          m.normals.insert(m.normals.end(), {nx, ny, nz});
          m.colors.insert(m.colors.end(), {0.2f + 0.8f * r, 0.2f + 0.8f * g, 0.6f});
        }
      }
      const auto row = static_cast<std::uint32_t>(slices + 1);
      for (int j = 0; j < stacks; ++j) {
        for (int i = 0; i < slices; ++i) {
          std::uint32_t a =
              base + static_cast<std::uint32_t>(j) * row + static_cast<std::uint32_t>(i);
          std::uint32_t b = a + row;  // one stack further south
          // Counter-clockwise seen from outside: a, b, b+1 and a, b+1, a+1.
          m.indices.insert(m.indices.end(), {a, b, b + 1, a, b + 1, a + 1});
        }
      }
    }
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  int size = 1024, runs = 3;
  std::string out;
  for (int i = 1; i < argc; ++i) {
    std::string a = argv[i];
    if (a == "--size" && i + 1 < argc) {
      size = std::atoi(argv[++i]);
    } else if (a == "--runs" && i + 1 < argc) {
      runs = std::atoi(argv[++i]);
    } else if (a == "--out" && i + 1 < argc) {
      out = argv[++i];
    } else {
      fmt::print(stderr, "usage: render_bench [--size N] [--runs N] [--out DIR]\n");
      return 2;
    }
  }
  try {
    auto t0 = Clock::now();
    lsys::mesh::Mesh m = spheres(16, 64, 32);
    double build = seconds_since(t0);
    fmt::print("mesh: {} triangles, {} vertices, built in {:.3f} s\n", m.triangle_count(),
               m.vertex_count(), build);

    lsys::render::Options o;
    o.width = o.height = size;
    o.view = lsys::render::View::Iso;
    lsys::render::Image img;
    double best = 1e30, first = 0;
    for (int r = 0; r < runs; ++r) {
      t0 = Clock::now();
      img = lsys::render::render_mesh(m, o);
      double s = seconds_since(t0);
      if (r == 0) first = s;
      best = std::min(best, s);
    }
    fmt::print("render_mesh {}x{} supersample {}: first {:.3f} s, best of {} {:.3f} s ({})\n", size,
               size, o.supersample, first, runs, best, best < 2.0 ? "under 2 s" : "OVER 2 s");
    if (!out.empty()) lsys::render::write_png(img, out + "/render_bench_mesh.png");

    // Honda's tree at n = 16, meshed with tubes.
    lsys::mesh::Mesh honda = lsys::mesh::build(honda_geometry(16));
    double honda_best = 1e30;
    for (int r = 0; r < runs; ++r) {
      t0 = Clock::now();
      lsys::render::render_mesh(honda, o);
      honda_best = std::min(honda_best, seconds_since(t0));
    }
    fmt::print("render_mesh Honda n=16 ({} triangles) {}x{}: best of {} {:.3f} s\n",
               honda.triangle_count(), size, size, runs, honda_best);

    // The vertices as a point cloud (about 540 k points).
    t0 = Clock::now();
    img = lsys::render::render_points(m.positions, m.colors, o);
    fmt::print("render_points {} points {}x{}: {:.3f} s\n", m.vertex_count(), size, size,
               seconds_since(t0));
    if (!out.empty()) {
      t0 = Clock::now();
      lsys::render::write_png(img, out + "/render_bench_points.png");
      fmt::print("write_png {}x{}: {:.3f} s\n", size, size, seconds_since(t0));
    }
  } catch (const std::runtime_error& e) {  // a bad mesh (RenderError) or a PNG not written
    fmt::print(stderr, "render_bench: {}\n", e.what());
    return 1;
  }
  return 0;
}
