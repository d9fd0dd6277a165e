#include "view_settings.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>

#include <fmt/format.h>

#include "companions.hpp"

namespace lsys::cpfg {

namespace {

// The numbers of `text`, commas and colons read as blanks.
std::vector<double> numbers(std::string text) {
  std::replace_if(
      text.begin(), text.end(), [](char c) { return c == ',' || c == ':'; }, ' ');
  std::istringstream in(text);
  std::vector<double> out;
  for (double v; in >> v;) out.push_back(v);
  return out;
}

std::optional<ir::Point3> vector3(const std::string& text) {
  const std::vector<double> v = numbers(text);
  if (v.size() < 3) return std::nullopt;
  return ir::Point3{v[0], v[1], v[2]};
}

// `tropism:` / `torque:`: fields T: (3 numbers), I:, A:, E:, S:.
std::string movement(const std::string& text, bool torque, ir::CpfgView& v) {
  std::string spaced = text;
  std::replace(spaced.begin(), spaced.end(), ',', ' ');
  const std::vector<std::string> w = words(spaced);
  ir::CpfgMovement m;
  m.torque = torque;
  std::optional<double> intensity;
  bool direction = false;
  for (std::size_t i = 0; i < w.size(); ++i) {
    const char field = w[i][0];
    std::vector<double> values;
    const std::size_t wanted = field == 'T' ? 3 : 1;
    std::string rest = w[i].size() > 2 ? w[i].substr(2) : "";  // "A:90"
    if (!rest.empty()) values.push_back(std::atof(rest.c_str()));
    while (values.size() < wanted && i + 1 < w.size()) values.push_back(std::atof(w[++i].c_str()));
    if (values.size() < wanted) return fmt::format("'{}' has too few numbers", w[i]);
    switch (field) {
      case 'T':
        m.direction = {values[0], values[1], values[2]};
        direction = true;
        break;
      case 'I': intensity = values[0]; break;
      case 'A': m.angle = values[0]; break;
      case 'E': m.elasticity = values[0]; break;
      case 'S': m.step = values[0]; break;
      default: return fmt::format("unknown field '{}'", w[i]);
    }
  }
  const double n = std::hypot(m.direction[0], m.direction[1], m.direction[2]);
  if (!direction || n == 0) return "no direction 'T: x y z'";
  // cpfg's length of it: 1/|T|, times the intensity clamped to [-1, 1] where one is given.
  const double scale = intensity ? std::clamp(*intensity / n, -1.0, 1.0) : 1 / n;
  if (scale == 0) return "an intensity of 0";
  for (double& c : m.direction) c *= scale;
  if (v.movements.size() == 10) return "more than 10 tropisms and torques";
  v.movements.push_back(m);
  return "";
}

}  // namespace

std::string read_view_setting(const std::string& label, const std::string& value,
                              const std::filesystem::path& dir, ir::CpfgView& v) {
  const std::vector<double> n = numbers(value);
  const std::vector<std::string> w = words(value);
  const auto need = [&](std::size_t count) {
    return n.size() >= count ? "" : fmt::format("'{}' needs {} number(s)", label, count);
  };
  if (label == "angle factor:" || label == "angle increment:") {
    if (!need(1).empty()) return need(1);
    if (label == "angle factor:" && n[0] == 0) return "'angle factor: 0' divides by 0";
    v.angle = label == "angle factor:" ? 360 / n[0] : n[0];
  } else if (label == "initial color:" || label == "color increment:") {
    if (!need(1).empty()) return need(1);
    (label == "initial color:" ? v.colour : v.colour_step) =
        static_cast<std::int32_t>(std::clamp(n[0], -1e9, 1e9));
  } else if (label == "initial line width:") {
    if (!need(1).empty()) return need(1);
    v.width = n[0];
    const char unit = w.size() >= 2 ? w[1][0] : ' ';
    v.line_style = unit == 'p'   ? ir::CpfgLineStyle::Pixel
                   : unit == 's' ? ir::CpfgLineStyle::Cylinder
                                 : ir::CpfgLineStyle::Polygon;
  } else if (label == "line width increment:") {
    if (!need(1).empty()) return need(1);
    v.width_step = n[0];
  } else if (label == "line style:") {
    const std::string s = w.empty() ? "" : w[0];
    if (s == "pixel" || s == "1") v.line_style = ir::CpfgLineStyle::Pixel;
    if (s == "polygon" || s == "2") v.line_style = ir::CpfgLineStyle::Polygon;
    if (s == "cylinder" || s == "3") v.line_style = ir::CpfgLineStyle::Cylinder;
  } else if (label == "initial scale:") {
    if (!need(1).empty()) return need(1);
    v.scale = n[0] == 0 ? 1 : n[0];
  } else if (label == "tropism direction:" || label == "viewpoint:" ||
             label == "view reference point:") {
    const std::optional<ir::Point3> p = vector3(value);
    if (!p) return fmt::format("'{}' needs x,y,z", label);
    (label == "viewpoint:"              ? v.viewpoint
     : label == "view reference point:" ? v.target
                                        : v.tropism) = *p;
  } else if (label == "twist of cylinders:") {
    if (w.empty() || (w[0] != "on" && w[0] != "off")) return "'twist of cylinders:' is on or off";
    v.twist_cylinders = w[0] == "on";
  } else if (label == "twist:") {
    if (!need(1).empty()) return need(1);
    v.twist = std::trunc(n[0]) * 0.1;  // cpfg reads a whole number of tenths of a degree
  } else if (label == "initial elasticity:" || label == "elasticity increment:") {
    if (!need(1).empty()) return need(1);
    (label == "initial elasticity:" ? v.elasticity : v.elasticity_step) = n[0];
  } else if (label == "tropism:" || label == "torque:") {
    return movement(value, label == "torque:", v);
  } else if (label == "contour sides:" || label == "polygonization level:") {
    if (!need(1).empty()) return need(1);
    const double sides = label == "contour sides:" ? n[0] : std::round(std::pow(2, n[0] + 1));
    v.sides = static_cast<std::uint32_t>(std::clamp(sides, 3.0, 64.0));
  } else if (label == "surface:") {
    if (w.size() < 3 || w[0].size() != 1)
      return "'surface:' needs a one-letter name, a file and a size";
    ir::CpfgSurface s;
    s.id = w[0][0];
    const std::uint32_t sp =
        w.size() >= 5 ? static_cast<std::uint32_t>(std::atoi(w[3].c_str())) : 0;
    const std::uint32_t tp =
        w.size() >= 5 ? static_cast<std::uint32_t>(std::atoi(w[4].c_str())) : 0;
    const std::string file = (dir / w[1]).string();
    const std::string why = read_surface(file, std::atof(w[2].c_str()), sp, tp, s);
    if (!why.empty())
      return fmt::format("the surface file '{}': {} (~{} draws nothing)", file, why, s.id);
    std::erase_if(v.surfaces, [&](const ir::CpfgSurface& x) { return x.id == s.id; });
    v.surfaces.push_back(std::move(s));
  } else if (label == "contour:") {
    if (w.size() < 2 || n.empty()) return "'contour:' needs a number and a file";
    ir::CpfgContour c;
    c.id = static_cast<std::int32_t>(std::clamp(n[0], -1e9, 1e9));
    const std::string file = (dir / w[1]).string();
    const std::string why = read_contour(file, c);
    if (!why.empty())
      return fmt::format("the contour file '{}': {} (@#({}) draws a circle)", file, why, c.id);
    v.contours.push_back(std::move(c));
  }
  return "";
}

}  // namespace lsys::cpfg
