// lsys convert: a point cloud in any format read, written in another (.xyz .ply .las .laz), so
// that what lsys reads can be seen and handed to other tools.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.hpp"

namespace lsys::cli {
namespace {

struct ConvertCommand {
  std::string input, output;
  bool skip_invalid = false;
};

int run_convert(const ConvertCommand& c) {
  if (!is_cloud(c.input))
    throw UsageError(
        fmt::format("convert {}: the input is a point cloud (.xyz .txt .csv .asc "
                    ".pts .ptx .ply .las .laz .e57)",
                    c.input));
  const std::string ext = lower_extension(c.output);
  if (ext != ".xyz" && ext != ".ply" && ext != ".las" && ext != ".laz")
    throw UsageError(
        fmt::format("-o {}: the cloud is written as .xyz, .ply, .las or .laz", c.output));
  core::ReadOptions o;
  o.skip_invalid = c.skip_invalid;
  o.colours = true;
  o.attributes = true;
  const core::PointCloud cloud = core::read_cloud(c.input, o);
  core::write_cloud(cloud, c.output);
  std::vector<std::string> kept;
  if (!cloud.rgb.empty()) kept.emplace_back("colours");
  if (!cloud.intensity.empty()) kept.emplace_back("intensity");
  if (!cloud.return_number.empty()) kept.emplace_back("returns");
  if (!cloud.classification.empty()) kept.emplace_back("classes");
  std::cerr << fmt::format(
      "{}: {} points{}{}\n", c.output, cloud.points.size(),
      kept.empty() ? "" : fmt::format(" with {}", fmt::join(kept, ", ")),
      cloud.skipped ? fmt::format(" ({} invalid skipped)", cloud.skipped) : "");
  return kOk;
}

std::function<int()> add_flags(CLI::App& app) {
  auto c = std::make_shared<ConvertCommand>();
  app.add_option("input", c->input, "The point cloud to read")->required();
  app.add_option("-o,--output", c->output, "The cloud to write: .xyz, .ply, .las or .laz")
      ->required();
  app.add_flag("--skip-invalid", c->skip_invalid,
               "Drop points with a coordinate that is not finite or too far from the origin");
  app.footer(
      "Writes the points in the input's own frame and units: .xyz as x y z text (and r g b in\n"
      "0..255 when the input has colours) to the micrometre, .ply as binary doubles, .las as\n"
      "LAS 1.2 (point format 0, or 2 with colours) scaled to 0.1 mm, .laz as that LAS\n"
      "compressed by LASzip's coder (chunks of 50 000 points). PLY, LAS and LAZ keep the\n"
      "points' intensity, return number, number of returns and classification where the input\n"
      "has them (LAS, LAZ, PLY; E57, PTS, PTX intensity). Reads LAZ of point formats 0-3 and 6-8,\n"
      "and E57: every scan of the file, its pose applied, points flagged invalid left out.\n\n" +
      std::string(kExitStatus));
  return [c] { return run_convert(*c); };
}

}  // namespace

Command make_convert() {
  return {"convert", "Convert a point cloud to .xyz, .ply, .las or .laz, as lsys reads it",
          add_flags};
}

}  // namespace lsys::cli
