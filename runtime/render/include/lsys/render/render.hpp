// Headless rendering through OSMesa (llvmpipe on the CPU): shaded meshes and point clouds to
// RGB images, composed into sheets and written as PNG. The only code that links OSMesa.
#pragma once

#include "lsys/core/error.hpp"

#include <array>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "lsys/mesh/mesh.hpp"

namespace lsys::render {

struct Image {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;  // row-major, top row first, 3 bytes a pixel
};

enum class View { Front, Side, Top, Iso };
enum class Projection { Orthographic, Perspective };

struct Options {
  int width = 800, height = 800;
  View view = View::Front;
  // Override the view's angles (degrees): azimuth around Z from the front (-Y) direction,
  // elevation above the horizontal.
  std::optional<double> azimuth, elevation;
  double roll = 0;  // the camera turned about its axis: up goes this many degrees anticlockwise
  Projection projection = Projection::Orthographic;
  std::array<float, 3> background{1, 1, 1};
  int supersample = 2;   // render at N times the size and average down
  float point_size = 2;  // for point clouds, in output pixels
  // Frame this box (min x y z, max x y z) instead of the subject's own bounds, so that
  // several pictures share one camera (the panels of a contact sheet).
  std::optional<std::array<double, 6>> frame;
};

struct RenderError : core::InputError {
  using core::InputError::InputError;
};

// A mesh shaded with a directional light and hemispheric ambient light; the camera frames
// the mesh's bounding box. Views (world Z up): Front looks from -Y toward +Y (+X right, +Z
// up), Side from +X toward -X (+Y right), Top down -Z (+X right, +Y up), Iso is azimuth 45,
// elevation 30. Orthographic: the projected box spans 90% of the limiting image direction (a
// 5% margin each side), centred. Perspective: 30 degree vertical field of view, the bounding
// sphere fitted the same way. Lighting per vertex: albedo * (hemisphere ambient blended by
// the world normal's z + diffuse from the upper left and in front as the camera sees it);
// back faces are lit with the flipped normal. Missing normals are computed, missing colours
// are light grey. Throws RenderError on sizes outside 1..16384, a supersample below 1,
// malformed meshes or non-finite vertices; supersampling is reduced to fit the renderer's
// maximum viewport.
Image render_mesh(const mesh::Mesh& m, const Options& o);
// Points (x y z, and optionally r g b per point in [0, 1]) drawn as round dots of
// o.point_size output pixels, framed as render_mesh frames a mesh. Without colours they are
// dark olive (light olive on a dark background).
Image render_points(const std::vector<float>& xyz, const std::vector<float>& rgb, const Options& o);
// Images side by side, padded to the tallest, with an optional label above each.
Image side_by_side(const std::vector<Image>& images, const std::vector<std::string>& labels = {});
// Images in a grid of `columns`, each panel labelled.
Image contact_sheet(const std::vector<Image>& images, const std::vector<std::string>& labels,
                    int columns);
// The height of the label strip above each labelled panel, in pixels.
inline constexpr int kLabelHeight = 22;
// The two above compose on the colour of the first image's top-left pixel (background in
// every render: the framing leaves a margin); these take the background explicitly. Labels
// are a 5x7 bitmap font drawn twice its size, dark on light backgrounds and light on dark
// ones; `labels` is empty or has one entry an image. Throws RenderError.
Image side_by_side(const std::vector<Image>& images, const std::vector<std::string>& labels,
                   const std::array<float, 3>& background);
Image contact_sheet(const std::vector<Image>& images, const std::vector<std::string>& labels,
                    int columns, const std::array<float, 3>& background);
// Writes through a temporary file and a rename (core::write_atomically). Throws RenderError
// for a malformed image, core::IoError when the file cannot be written.
void write_png(const Image& image, const std::string& path);
// Reads a PNG (for tests).
Image read_png(const std::string& path);

}  // namespace lsys::render
