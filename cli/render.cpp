// lsys render: .lsys files or point clouds → a PNG picture, two side by side, or a contact
// sheet of every derivation step.
#include "render.hpp"

#include <filesystem>
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "lsys/core/point_cloud.hpp"
#include "lsys/mesh/mesh.hpp"
#include "lsys/render/render.hpp"

namespace lsys::cli {

namespace fs = std::filesystem;

namespace {

// A cloud's points to draw, relative to its origin and turned so that `up` is Z (as `extract
// --up` turns it, so that it stands beside the grammar extracted from it), with its colours.
void cloud_points(const std::string& path, core::Up up, std::vector<float>& xyz,
                  std::vector<float>& rgb) {
  core::ReadOptions options;
  options.up = up;
  options.colours = true;
  core::PointCloud cloud;
  try {
    cloud = core::read_cloud(path, options);
  } catch (const core::CloudUnreadable& error) {
    throw IoError(error.what());
  }
  if (cloud.points.empty())
    throw render::RenderError(fmt::format("{}: the cloud has no points", path));
  xyz.reserve(3 * cloud.points.size());
  for (const Eigen::Vector3f& p : cloud.points) xyz.insert(xyz.end(), {p.x(), p.y(), p.z()});
  rgb.reserve(3 * cloud.rgb.size());
  for (const std::array<float, 3>& c : cloud.rgb) rgb.insert(rgb.end(), c.begin(), c.end());
}

std::array<float, 3> parse_colour(const std::string& s) {
  if (s == "white") return {1, 1, 1};
  if (s == "black") return {0, 0, 0};
  std::array<float, 3> c{};
  char extra = 0;
  if (std::sscanf(s.c_str(), "%f,%f,%f%c", &c[0], &c[1], &c[2], &extra) != 3)
    throw UsageError(fmt::format("--background {}: expected R,G,B, white or black", s));
  bool bytes = c[0] > 1 || c[1] > 1 || c[2] > 1;
  for (float& v : c) {
    if (bytes) v /= 255;
    if (!(v >= 0 && v <= 1)) throw UsageError(fmt::format("--background {}: out of range", s));
  }
  return c;
}

render::Options render_options(const RenderCommand& c) {
  render::Options o;
  char x = 0, extra = 0;
  if (std::sscanf(c.size.c_str(), "%d%c%d%c", &o.width, &x, &o.height, &extra) != 3 ||
      (x != 'x' && x != 'X') || o.width <= 0 || o.height <= 0 || o.width > 16384 ||
      o.height > 16384)
    throw UsageError(fmt::format("--size {}: expected WxH, each from 1 to 16384", c.size));
  o.view = c.view == "side"  ? render::View::Side
           : c.view == "top" ? render::View::Top
           : c.view == "iso" ? render::View::Iso
                             : render::View::Front;
  o.azimuth = c.azimuth;
  o.elevation = c.elevation;
  o.projection = c.perspective ? render::Projection::Perspective : render::Projection::Orthographic;
  o.background = parse_colour(c.background.value_or("1,1,1"));
  o.supersample = c.supersample;
  return o;
}

// A cpfg object is seen from its view file's viewpoint, on its colour map's background,
// unless the command line says otherwise.
render::Options cpfg_view(const ir::Program& p, const RenderCommand& c, render::Options o) {
  if (!p.cpfg) return o;
  const ir::CpfgView& v = p.view;
  if (!c.background && !v.colours.empty()) o.background = v.background;
  // cpfg's (X, Y, Z) is our (X, -Z, Y); the camera's angles are those of the eye's direction.
  const double x = v.viewpoint[0] - v.target[0], y = -(v.viewpoint[2] - v.target[2]),
               z = v.viewpoint[1] - v.target[1];
  const double r = std::sqrt(x * x + y * y + z * z);
  if (c.view || c.azimuth || c.elevation || !(r > 0)) return o;
  o.azimuth = std::atan2(x, -y) * 180 / M_PI;
  o.elevation = std::asin(z / r) * 180 / M_PI;
  o.roll = v.twist;
  return o;
}

std::optional<std::array<double, 6>> box_of(const mesh::Mesh& m) {
  if (m.positions.empty()) return std::nullopt;
  std::array<double, 6> b{1e300, 1e300, 1e300, -1e300, -1e300, -1e300};
  for (std::size_t i = 0; i < m.positions.size(); ++i) {
    b[i % 3] = std::min<double>(b[i % 3], m.positions[i]);
    b[3 + i % 3] = std::max<double>(b[3 + i % 3], m.positions[i]);
  }
  return b;
}

void save_png(const render::Image& image, const std::string& path) {
  try {
    render::write_png(image, path);
  } catch (const render::RenderError& e) {
    throw IoError(e.what());
  }
}

std::function<int()> add_flags(CLI::App& app) {
  auto c = std::make_shared<RenderCommand>();
  app.add_option("inputs", c->inputs, "One or two .lsys (or cpfg .l) files or point clouds")
      ->required();
  app.add_option("-o,--output", c->output, "OUT.png")->required();
  app.add_option("--size", c->size, "Image size WxH (default 800x800)");
  app.add_option("--view", c->view, "front, side, top or iso")
      ->check(CLI::IsMember({"front", "side", "top", "iso"}));
  app.add_option("--azimuth", c->azimuth, "Camera angle around Z from the front, degrees");
  app.add_option("--elevation", c->elevation, "Camera angle above the horizon, degrees");
  app.add_flag("--perspective", c->perspective, "Perspective instead of orthographic");
  app.add_option("--background", c->background, "R,G,B (0-1 or 0-255), white or black");
  app.add_option("--ssaa", c->supersample, "Supersampling factor")->check(CLI::Range(1, 4));
  add_choice<core::Up>(app, "--up", c->up, up_axes(),
                       "A point cloud's up axis, as for extract: z (default), y or x");
  app.add_flag("--steps", c->steps,
               "Draw every derivation step 0..n into one contact sheet (a cpfg object's "
               "animate file's frames)");
  app.add_flag("--same-scale", c->same_scale,
               "With --steps: frame every panel like the last step, to show growth");
  add_geometry(app, c->geometry);
  return [c] { return run_render(*c); };
}

}  // namespace

int run_render(const RenderCommand& c) {
  if (c.inputs.empty() || c.inputs.size() > 2)
    throw UsageError("render takes one input, or two to draw side by side");
  if (lower_extension(c.output) != ".png")
    throw UsageError(fmt::format("-o {}: the output is a .png file", c.output));
  check_output("-o", c.output, c.inputs);
  render::Options o = render_options(c);
  const GeometryArgs geometry = c.geometry.beside(c.output);
  std::vector<render::Image> images;
  std::vector<std::string> labels;
  for (const std::string& in : c.inputs) {
    if (is_cloud(in)) {
      if (c.steps) throw UsageError("--steps needs a .lsys file, not a point cloud");
      std::vector<float> xyz, rgb;
      cloud_points(in, c.up, xyz, rgb);
      images.push_back(render::render_points(xyz, rgb, o));
      labels.push_back(
          fmt::format("{} ({} points)", fs::path(in).filename().string(), xyz.size() / 3));
      continue;
    }
    Compilation comp;
    if (auto status = compile(in, c.geometry.compile_options(), comp)) return *status;
    const ir::Program& p = *comp.program;
    if (c.steps) {
      if (c.inputs.size() != 1) throw UsageError("--steps draws one .lsys file");
      // Every step, or a cpfg object's animation frames.
      std::vector<std::uint32_t> steps = p.view.frames;
      if (steps.empty())
        for (std::uint32_t n = 0; n <= p.derivation_length; ++n) steps.push_back(n);
      constexpr std::size_t kMaxPanels = 100;
      if (steps.size() > kMaxPanels)
        throw UsageError(fmt::format(
            "--steps draws at most {} panels; '{}' gives {} (steps {} to {}{}): choose fewer "
            "with -n",
            kMaxPanels, in, steps.size(), steps.front(), steps.back(),
            p.view.frames.empty() ? "" : ", its animate file's frames"));
      // Each panel is framed by itself, or, with --same-scale, like the last step.
      std::vector<mesh::Mesh> meshes;
      for (const std::uint32_t n : steps) meshes.push_back(mesh_of(p, geometry, n));
      if (c.same_scale) o.frame = box_of(meshes.back());
      std::vector<render::Image> panels;
      std::vector<std::string> names;
      for (std::size_t k = 0; k < steps.size(); ++k) {
        panels.push_back(render::render_mesh(meshes[k], cpfg_view(p, c, o)));
        names.push_back(fmt::format("n = {}", steps[k]));
      }
      int columns = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(panels.size()))));
      save_png(render::contact_sheet(panels, names, columns), c.output);
      return kOk;
    }
    images.push_back(
        render::render_mesh(mesh_of(p, geometry, p.derivation_length), cpfg_view(p, c, o)));
    labels.push_back(fs::path(in).filename().string());
  }
  save_png(images.size() == 1 ? images.front() : render::side_by_side(images, labels), c.output);
  return kOk;
}

Command make_render() {
  return {"render",
          "Render a .lsys file or a point cloud (.xyz .txt .csv .asc .pts .ptx .ply .las .laz "
          ".e57) to PNG; "
          "two inputs side by side",
          add_flags};
}

}  // namespace lsys::cli
