// lsys convert: a point cloud in any format read, written in another (.xyz .ply .las .laz), so
// that what lsys reads can be seen and handed to other tools.
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "commands.hpp"
#include "lsys/core/files.hpp"

namespace lsys::cli {
namespace {

struct ConvertCommand {
  std::string input, output;
  bool skip_invalid = false;
};

// A cpfg file written as .lsys, where it can be.
int convert_grammar(const ConvertCommand& c) {
  if (lower_extension(c.output) != ".lsys")
    throw UsageError(fmt::format("-o {}: a cpfg file is converted to .lsys", c.output));
  Conversion k = convert_cpfg(c.input);
  if (!k.unreadable.empty()) {
    std::cerr << fmt::format("lsys: cannot read '{}': {}\n", c.input, k.unreadable);
    return kIo;
  }
  k.diagnostics.render(std::cerr, k.sources);
  if (!k.text) {
    std::cerr << fmt::format("{}: not converted (see the errors above)\n", c.input);
    return kInvalid;
  }
  core::write_file_atomically(c.output, *k.text);
  std::cerr << fmt::format("{}: written from {}\n", c.output, c.input);
  return kOk;
}

int run_convert(const ConvertCommand& c) {
  if (is_cpfg(c.input, Dialect::Auto)) return convert_grammar(c);
  if (!is_cloud(c.input))
    throw UsageError(
        fmt::format("convert {}: the input is a point cloud (.xyz .txt .csv .asc "
                    ".pts .ptx .ply .las .laz .e57) or a cpfg file (.l)",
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
  app.add_option("input", c->input, "The point cloud (or cpfg .l file) to read")->required();
  app.add_option("-o,--output", c->output,
                 "The cloud to write: .xyz, .ply, .las or .laz (a .lsys for a cpfg file)")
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
      "and E57: every scan of the file, its pose applied, points flagged invalid left out.\n\n"
      "A cpfg file (.l) is written as .lsys, formatted, where what it says can be said in\n"
      ".lsys (its macros expanded, its comments left out); what cannot (statement blocks,\n"
      "variables, predecessors of several modules, func, printf) is named, and nothing is\n"
      "written.\n\n" +
      std::string(kExitStatus));
  return [c] { return run_convert(*c); };
}

}  // namespace

Command make_convert() {
  return {"convert",
          "Convert a point cloud to .xyz, .ply, .las or .laz, as lsys reads it (or a cpfg file "
          "to .lsys)",
          add_flags};
}

}  // namespace lsys::cli
