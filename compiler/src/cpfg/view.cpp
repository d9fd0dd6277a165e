#include "view.hpp"

#include <filesystem>
#include <sstream>

#include <fmt/format.h>

#include "companions.hpp"
#include "lsys/core/files.hpp"
#include "view_settings.hpp"

namespace lsys::cpfg {

namespace fs = std::filesystem;

namespace {

constexpr std::size_t kMaxFileBytes = std::size_t{16} << 20;

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    out.push_back(line);
  }
  return out;
}

// A number of a .func file: cpfg reads them as C floats.
std::optional<double> single(const std::string& word) {
  char* end = nullptr;
  const float v = std::strtof(word.c_str(), &end);
  if (end == word.c_str()) return std::nullopt;
  return static_cast<double>(v);
}

// cpfg's function when a file cannot be read: four points on y = 0.
ir::CpfgFunction zero() {
  return ir::CpfgFunction{{0, 0, 0, 1}, {0, 0, 0, 0}, 0};
}

// One function from lines[i...] ("range:" legacy, or after a "fver 1 1" line); advances i.
// Returns why it is malformed, or "".
std::string parse_function(const std::vector<std::string>& lines, std::size_t& i,
                           std::int32_t legacy_samples, ir::CpfgFunction& f, std::string& name) {
  const auto need = [&](std::string_view label) -> std::optional<std::vector<std::string>> {
    if (i >= lines.size()) return std::nullopt;
    std::vector<std::string> w = words(lines[i]);
    if (w.size() < 2 || w[0] != label) return std::nullopt;
    ++i;
    return w;
  };
  if (i < lines.size() && lines[i].rfind("range:", 0) == 0) {
    ++i;
    f.samples = legacy_samples;
  } else {
    if (i >= lines.size() || words(lines[i]) != std::vector<std::string>{"fver", "1", "1"})
      return "expected 'fver 1 1' or 'range:'";
    ++i;
    const auto named = need("name:");
    if (!named) return "expected 'name:'";
    name = (*named)[1];
    auto samples = need("samples:");
    if (!samples) return "expected 'samples:'";
    f.samples = std::atoi((*samples)[1].c_str());
    if (i < lines.size() && !lines[i].empty() && lines[i][0] == 'b') i += 2;
    if (i < lines.size() && !lines[i].empty() && lines[i][0] == 'm') {
      const std::vector<std::string> w = words(lines[i]);
      i += 1 + (w.size() > 1 ? static_cast<std::size_t>(std::max(0, std::atoi(w[1].c_str()))) : 0);
    }
    ++i;  // flip: (an editor's setting)
  }
  auto points = need("points:");
  if (!points) return "expected 'points:'";
  const int n = std::atoi((*points)[1].c_str());
  if (n < 4) return fmt::format("{} points (a function needs 4 or more)", n);
  for (int k = 0; k < n; ++k, ++i) {
    if (i >= lines.size()) return fmt::format("the file ends after {} of its {} points", k, n);
    const std::vector<std::string> w = words(lines[i]);
    const std::optional<double> x = w.size() >= 2 ? single(w[0]) : std::nullopt;
    const std::optional<double> y = w.size() >= 2 ? single(w[1]) : std::nullopt;
    if (!x || !y || w.size() > 3) return fmt::format("point {} is not 'x y [multiplicity]'", k + 1);
    const int times = w.size() == 3 ? static_cast<int>(std::strtof(w[2].c_str(), nullptr)) : 1;
    for (int m = 0; m < std::min(times, 1000); ++m) {
      f.x.push_back(*x);
      f.y.push_back(*y);
    }
  }
  if (f.x.size() < 4) return "fewer than 4 points once multiplicities are counted";
  return "";
}

// A curve file: labelled lines, `points: N` then N lines of `dimension` numbers (x y [z]
// [multiplicity]); only the first block of points is the curve. Returns why it is malformed.
std::string read_curve(const std::string& file, ir::CpfgCurve& curve) {
  std::string text;
  try {
    text = core::read_file(file, kMaxFileBytes, "a curve file");
  } catch (const core::ReadError& e) {
    return e.reason;
  }
  std::size_t dimension = 2, wanted = 0, read = 0;
  bool started = false;
  for (const std::string& line : lines_of(text)) {
    const std::vector<std::string> w = words(line);
    if (w.empty() || line.rfind("//", 0) == 0) continue;
    if (w[0] == "points:") {
      if (started) break;  // a nested curve
      started = true;
      wanted = w.size() > 1 ? static_cast<std::size_t>(std::max(0, std::atoi(w[1].c_str()))) : 0;
      dimension = 2;
    } else if (w[0] == "dim:" || w[0] == "dimension:") {
      dimension = w.size() > 1 ? static_cast<std::size_t>(std::max(0, std::atoi(w[1].c_str()))) : 0;
    } else if (w[0] == "type:") {
      const std::string t = w.size() > 1 ? w[1] : "";
      using T = ir::CpfgCurve::Type;
      curve.type = t == "bspline-endpoint"  ? T::Endpoint
                   : t == "bspline-closed"  ? T::Closed
                   : t == "bspline-phantom" ? T::Phantom
                   : t == "bezier"          ? T::Bezier
                                            : T::BSpline;
      if (t == "bezier-surface") return "a Bezier surface is not a curve lsys reads";
    } else if (line.find(':') == std::string::npos && line.size() > 2 && started && read < wanted) {
      if (w.size() != dimension || dimension < 2 || dimension > 4)
        return fmt::format("point {} has {} numbers, the dimension is {}", read + 1, w.size(),
                           dimension);
      const double x = std::atof(w[0].c_str()), y = std::atof(w[1].c_str());
      const double z = dimension > 2 ? std::atof(w[2].c_str()) : 0;
      const int times = dimension > 3 ? static_cast<int>(std::atof(w[3].c_str())) : 1;
      for (int m = 0; m < std::min(times, 1000); ++m) curve.points.push_back({x, y, z});
      ++read;
    }
  }
  if (!started || read < wanted) return "it has no 'points:' block of that many points";
  return "";
}

// The cpfg command line in the object's specifications that names the L-system:
// cpfg [options] X.l X.v [X.a], its words after "cpfg".
std::vector<std::string> command_line(const fs::path& l) {
  std::string spec;
  try {
    spec = core::read_file((l.parent_path() / "specifications").string(), kMaxFileBytes,
                           "specifications");
  } catch (const core::ReadError&) {
  }
  for (const std::string& line : lines_of(spec)) {
    const std::vector<std::string> w = words(line);
    if (w.empty() || w[0] != "cpfg") continue;
    if (std::find(w.begin(), w.end(), l.filename().string()) != w.end()) return w;
  }
  return {};
}

}  // namespace

Companions find_companions(const std::string& lsystem) {
  const fs::path l(lsystem);
  const fs::path dir = l.parent_path();
  std::error_code ec;
  Companions c;
  const std::vector<std::string> w = command_line(l);
  for (std::size_t i = 1; i < w.size(); ++i) {
    const fs::path ext = fs::path(w[i]).extension();
    if (ext == ".v" && !c.view && fs::is_regular_file(dir / w[i], ec))
      c.view = (dir / w[i]).string();
    if (ext == ".a" && !c.animation && fs::is_regular_file(dir / w[i], ec))
      c.animation = (dir / w[i]).string();
    // -m FILE and -M FILE (or -m1, -M1) give the colours cpfg draws with; the last one wins.
    if ((w[i] == "-m" || w[i] == "-m1" || w[i] == "-M" || w[i] == "-M1") && i + 1 < w.size()) {
      c.colours = (dir / w[i + 1]).string();
      c.materials = w[i][1] == 'M';
    }
  }
  fs::path same = l;
  same.replace_extension(".v");
  if (!c.view && fs::is_regular_file(same, ec)) c.view = same.string();
  same.replace_extension(".a");
  if (!c.animation && fs::is_regular_file(same, ec)) c.animation = same.string();
  return c;
}

namespace {

ViewData read_view(const std::string& view, SourceSet& sources, Diagnostics& diagnostics,
                   const PreprocessOptions& options) {
  std::string text;
  try {
    text = core::read_file(view, kMaxFileBytes, "a view file");
  } catch (const core::ReadError& e) {
    diagnostics.warning(Span{}, fmt::format("cannot read the view file '{}': {}", view, e.reason));
    return {};
  }
  ViewData data;
  data.settings.has_view_file = true;
  const std::uint32_t id = sources.add(view, std::move(text));
  Diagnostics ignored;  // the view file's own syntax is not lsys's to judge
  const Preprocessed pre = preprocess(id, sources, ignored, options);
  std::vector<ir::CpfgFunction>& out = data.functions;
  const fs::path dir = fs::path(view).parent_path();
  std::size_t start = 0;
  for (std::size_t end = 0; end <= pre.text.text.size(); ++end) {
    if (end < pre.text.text.size() && pre.text.text[end] != '\n') continue;
    const std::string line = pre.text.text.substr(start, end - start);
    const Span at = start < pre.text.origin.size() ? pre.text.origin[start] : Span{id, 0, 1, 1};
    start = end + 1;
    const std::vector<std::string> w = words(line);
    const bool single_function = w.size() >= 2 && w[0] == "function:";
    const bool set = w.size() >= 3 && w[0] == "function" && w[1] == "set:";
    const std::size_t first = line.find_first_not_of(" \t"), colon = line.find(':');
    if (!single_function && !set && colon != std::string::npos && first < colon &&
        w[0] != "curve:") {
      const std::string why = read_view_setting(line.substr(first, colon + 1 - first),
                                                line.substr(colon + 1), dir, data.settings);
      if (!why.empty()) diagnostics.warning(at, fmt::format("the view file: {}", why));
      continue;
    }
    if (w.size() >= 2 && w[0] == "curve:") {
      const std::string file = (dir / w[1]).string();
      ir::CpfgCurve curve;
      if (w.size() >= 3)
        curve.samples = static_cast<std::uint32_t>(std::clamp(std::atoi(w[2].c_str()), 2, 100000));
      const std::string why = read_curve(file, curve);
      if (!why.empty()) {
        diagnostics.warning(
            at, fmt::format("the curve file '{}': {} (the curve is 0, as in cpfg)", file, why));
        curve.points.clear();
      }
      data.curves.push_back(std::move(curve));
      continue;
    }
    if (!single_function && !set) continue;
    const std::string file = (dir / w[set ? 2 : 1]).string();
    std::string content;
    try {
      content = core::read_file(file, kMaxFileBytes, "a function file");
    } catch (const core::ReadError& e) {
      diagnostics.warning(at, fmt::format("cannot read the function file '{}': {} (its "
                                          "functions are 0, as in cpfg)",
                                          file, e.reason));
      if (set) out.clear();
      if (single_function) out.push_back(zero());
      data.gallery_names.clear();
      continue;
    }
    const std::vector<std::string> lines = lines_of(content);
    std::size_t i = 0;
    const auto load = [&](std::int32_t legacy_samples) {
      ir::CpfgFunction f;
      std::string name;
      const std::string why = parse_function(lines, i, legacy_samples, f, name);
      if (set) data.gallery_names.push_back(name);
      if (!why.empty()) {
        diagnostics.warning(
            at, fmt::format("'{}', line {}: {} (the function is 0, as in cpfg)", file, i + 1, why));
        f = zero();
      }
      out.push_back(std::move(f));
      return why.empty();
    };
    data.gallery_names.clear();
    if (single_function) {
      load(w.size() >= 3 ? std::atoi(w[2].c_str()) : -1);
      continue;
    }
    out.clear();
    const std::vector<std::string> head =
        lines.size() >= 2 ? words(lines[1]) : std::vector<std::string>{};
    if (lines.empty() || words(lines[0]) != std::vector<std::string>{"funcgalleryver", "1", "1"} ||
        head.size() < 2 || head[0] != "items:") {
      diagnostics.warning(at, fmt::format("'{}' is not a function gallery ('funcgalleryver 1 1', "
                                          "'items: N')",
                                          file));
      continue;
    }
    i = 2;
    const int items = std::atoi(head[1].c_str());
    // After a malformed item the rest cannot be found: they are 0, as cpfg's missing items.
    int k = 0;
    while (k < items && k < 10000 && load(100)) ++k;
    for (++k; k < items && k < 10000; ++k) {
      out.push_back(zero());
      data.gallery_names.emplace_back();
    }
  }
  return data;
}

}  // namespace

ViewData read_companions(const std::string& lsystem, SourceSet& sources, Diagnostics& diagnostics,
                         const PreprocessOptions& options) {
  const Companions c = find_companions(lsystem);
  ViewData data = c.view ? read_view(*c.view, sources, diagnostics, options) : ViewData{};
  if (c.animation) {
    Animation a;
    const std::string why = read_animation(*c.animation, a);
    if (why.empty())
      data.animation = a;
    else
      diagnostics.warning(Span{}, fmt::format("the animate file '{}': {} (render --steps draws "
                                              "every step)",
                                              *c.animation, why));
  }
  if (c.colours) {
    const std::string why = c.materials ? read_materials(*c.colours, data.settings)
                                        : read_colour_map(*c.colours, data.settings);
    if (!why.empty())
      diagnostics.warning(Span{},
                          fmt::format("the {} '{}': {} (drawn in lsys's colours)",
                                      c.materials ? "materials" : "colour map", *c.colours, why));
  }
  return data;
}

}  // namespace lsys::cpfg
