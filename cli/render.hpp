// lsys render: its options, declared here because the demo renders too.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "common.hpp"

namespace lsys::cli {

struct RenderCommand {
  std::vector<std::string> inputs;  // one or two: .lsys files or point clouds
  std::string output;
  GeometryArgs geometry;
  std::string size = "800x800";
  std::optional<std::string> view;  // front unless given (a cpfg object's own view)
  std::optional<double> azimuth, elevation;
  bool perspective = false;
  std::optional<std::string> background;  // white unless given (a cpfg object's own)
  int supersample = 2;
  bool steps = false;         // a contact sheet of every derivation step
  bool same_scale = false;    // its panels framed alike
  core::Up up = core::Up::Z;  // of the point clouds drawn
};
int run_render(const RenderCommand& c);

}  // namespace lsys::cli
