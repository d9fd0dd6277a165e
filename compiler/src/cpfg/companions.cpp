#include "companions.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <optional>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "lsys/core/files.hpp"

namespace lsys::cpfg {

namespace {

constexpr std::size_t kMaxFileBytes = std::size_t{64} << 20;
constexpr std::size_t kMaxPatches = 64;  // cpfg's own bound
constexpr std::size_t kMaxPoints = 100000;

// The file's text, or why it cannot be read (in `why`).
std::optional<std::string> contents(const std::string& file, std::string_view what,
                                    std::string& why) {
  try {
    return core::read_file(file, kMaxFileBytes, what);
  } catch (const core::ReadError& e) {
    why = e.reason;
    return std::nullopt;
  }
}

std::optional<double> number(const std::string& word) {
  char* end = nullptr;
  const double v = std::strtod(word.c_str(), &end);
  if (end == word.c_str() || *end != '\0' || !std::isfinite(v)) return std::nullopt;
  return v;
}

// Whitespace-separated words, read in order.
class Words {
 public:
  explicit Words(const std::string& text) {
    std::istringstream in(text);
    for (std::string w; in >> w;) words_.push_back(std::move(w));
  }
  bool done() const { return next_ >= words_.size(); }
  const std::string& peek() const { return words_[next_]; }
  std::string take() { return done() ? std::string() : words_[next_++]; }
  std::optional<double> take_number() {
    if (done()) return std::nullopt;
    std::optional<double> v = number(words_[next_]);
    if (v) ++next_;
    return v;
  }
  // Skips to just after `word`; false when it never comes.
  bool skip_past(std::string_view word) {
    while (!done())
      if (take() == word) return true;
    return false;
  }
  // `X: x Y: y Z: z` after `label`.
  std::optional<ir::Point3> labelled_point(std::string_view label) {
    if (!skip_past(label)) return std::nullopt;
    ir::Point3 p{};
    for (double& c : p) {
      take();
      const std::optional<double> v = take_number();
      if (!v) return std::nullopt;
      c = *v;
    }
    return p;
  }

 private:
  std::vector<std::string> words_;
  std::size_t next_ = 0;
};

ir::Point3 sub(const ir::Point3& a, const ir::Point3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
double dot(const ir::Point3& a, const ir::Point3& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
ir::Point3 cross(const ir::Point3& a, const ir::Point3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
ir::Point3 unit(const ir::Point3& a) {
  const double n = std::sqrt(dot(a, a));
  return n > 0 ? ir::Point3{a[0] / n, a[1] / n, a[2] / n} : a;
}

}  // namespace

std::vector<std::string> words(const std::string& text) {
  std::istringstream in(text);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

std::string read_surface(const std::string& file, double size, std::uint32_t s, std::uint32_t t,
                         ir::CpfgSurface& out) {
  std::string why;
  const std::optional<std::string> text = contents(file, "a surface file", why);
  if (!text) return why;
  Words w(*text);
  for (int k = 0; k < 6; ++k)
    if (!w.take_number()) return "it does not start with its bounding box (six numbers)";
  std::uint32_t precision = 5;
  if (!w.done() && w.peek() == "PRECISION") {
    w.take();
    w.take();
    const std::optional<double> p = w.take_number();
    if (!p) return "'PRECISION S:' has no number";
    precision = static_cast<std::uint32_t>(std::clamp(*p, 1.0, 10.0));
    w.take();
    w.take_number();
  }
  const std::optional<ir::Point3> contact = w.labelled_point("POINT");
  const std::optional<ir::Point3> end = w.labelled_point("POINT");
  const std::optional<ir::Point3> heading = w.labelled_point("HEADING");
  const std::optional<ir::Point3> up = w.labelled_point("UP");
  if (!contact || !end || !heading || !up)
    return "its head needs CONTACT POINT, END POINT, HEADING and UP, each 'X: x Y: y Z: z'";
  if (!w.skip_past("SIZE:")) return "its head has no 'SIZE:'";
  const std::optional<double> reference = w.take_number();
  if (!reference || *reference <= 0) return "'SIZE:' is not a positive number";
  // The file's frame: L = H x U, then U = L x H.
  const ir::Point3 h = unit(*heading);
  const ir::Point3 l = cross(h, unit(*up));
  const ir::Point3 u = cross(l, h);
  const double scale = (size > 0 ? size : 1) / *reference;
  const auto place = [&](const ir::Point3& p) {
    const ir::Point3 d = sub(p, *contact);
    return ir::Point3{scale * dot(d, l), scale * dot(d, h), scale * dot(d, u)};
  };
  out.end = place(*end);
  out.s = s > 0 ? std::min<std::uint32_t>(s, 10) : precision;
  out.t = t > 0 ? std::min<std::uint32_t>(t, 10) : precision;
  while (!w.done()) {
    const std::string name = w.take();
    if (!w.skip_past("BR:") || w.done())
      return fmt::format("patch '{}' has no colour and neighbour lines (ending 'BR: name')", name);
    w.take();
    std::array<ir::Point3, 16> patch{};
    for (ir::Point3& p : patch)
      for (double& c : p) {
        const std::optional<double> v = w.take_number();
        if (!v) return fmt::format("patch '{}' does not have 16 control points", name);
        c = *v;
      }
    if (out.patches.size() == kMaxPatches)
      return fmt::format("it has more than {} patches", kMaxPatches);
    for (ir::Point3& p : patch) p = place(p);
    out.patches.push_back(patch);
  }
  if (out.patches.empty()) return "it has no patch";
  return "";
}

std::string read_contour(const std::string& file, ir::CpfgContour& out) {
  std::string why;
  const std::optional<std::string> text = contents(file, "a contour file", why);
  if (!text) return why;
  std::istringstream in(*text);
  std::vector<std::vector<std::string>> lines;
  for (std::string line; std::getline(in, line);) {
    std::vector<std::string> w = words(line);
    if (!w.empty()) lines.push_back(std::move(w));
  }
  if (lines.empty()) return "it is empty";
  std::size_t count = 0, first = 0, dimension = 3;
  if (lines[0][0] == "cver") {
    for (first = 1; first < lines.size() && !number(lines[first][0]); ++first) {
      const std::vector<std::string>& w = lines[first];
      if (w[0] == "points:" && w.size() >= 2) count = std::strtoul(w[1].c_str(), nullptr, 10);
      if (w[0] == "type:" && w.size() >= 2) out.closed = w[1][0] == 'c';
    }
  } else {
    const std::vector<std::string>& w = lines[0];
    if (w.size() < 3 || !number(w[0]) || !number(w[1]))
      return "its first line is neither 'cver 1 x' nor 'points dimension open|closed'";
    count = std::strtoul(w[0].c_str(), nullptr, 10);
    dimension = std::strtoul(w[1].c_str(), nullptr, 10);
    out.closed = w[2] == "closed";
    first = 1;
  }
  if (count < 2 || count > kMaxPoints) return fmt::format("{} points", count);
  if (dimension < 2 || dimension > 3) return fmt::format("points of dimension {}", dimension);
  for (std::size_t k = 0; k < count; ++k) {
    if (first + k >= lines.size())
      return fmt::format("the file ends after {} of its {} points", k, count);
    const std::vector<std::string>& w = lines[first + k];
    ir::Point3 p{0, 0, 0};
    for (std::size_t c = 0; c < dimension; ++c) {
      const std::optional<double> v = c < w.size() ? number(w[c]) : std::nullopt;
      if (!v) return fmt::format("point {} is not {} numbers", k + 1, dimension);
      p[c] = *v;
    }
    const std::optional<double> m = w.size() > dimension ? number(w[dimension]) : 1.0;
    const int times = m ? static_cast<int>(std::clamp(*m, 1.0, 1000.0)) : 1;
    for (int r = 0; r < times && out.points.size() < kMaxPoints; ++r) out.points.push_back(p);
  }
  if (out.points.size() < 4) return "a contour needs 4 control points or more";
  return "";
}

std::string read_colour_map(const std::string& file, ir::CpfgView& view) {
  std::string why;
  const std::optional<std::string> bytes = contents(file, "a colour map", why);
  if (!bytes) return why;
  if (bytes->size() < 768)
    return fmt::format("{} bytes (a colour map is 256 RGB triples, 768 bytes)", bytes->size());
  view.colours.assign(256, {});
  for (std::size_t i = 0; i < 256; ++i)
    for (std::size_t c = 0; c < 3; ++c)
      view.colours[i][c] =
          static_cast<float>(static_cast<unsigned char>((*bytes)[3 * i + c])) / 255;
  view.background = view.colours[0];
  return "";
}

std::string read_materials(const std::string& file, ir::CpfgView& view) {
  std::string why;
  const std::optional<std::string> bytes = contents(file, "a materials file", why);
  if (!bytes) return why;
  if (bytes->size() < 15 || bytes->size() % 15 != 0)
    return fmt::format("{} bytes (materials are records of 15 bytes)", bytes->size());
  view.colours.assign(256, {1, 1, 1});
  view.background = {0, 0, 0};
  const auto byte = [&](std::size_t i) {
    return static_cast<float>(static_cast<unsigned char>((*bytes)[i])) / 255;
  };
  for (std::size_t r = 0; r + 15 <= bytes->size(); r += 15) {
    const std::size_t index = static_cast<unsigned char>((*bytes)[r]);
    view.colours[index] = {byte(r + 5), byte(r + 6), byte(r + 7)};
    if (index == 0) view.background = {byte(r + 8), byte(r + 9), byte(r + 10)};
  }
  return "";
}

std::string read_animation(const std::string& file, Animation& out) {
  std::string why;
  const std::optional<std::string> text = contents(file, "an animate file", why);
  if (!text) return why;
  std::istringstream in(*text);
  for (std::string line; std::getline(in, line);) {
    const std::size_t colon = line.find(':');
    if (colon == std::string::npos) continue;
    const std::string key = line.substr(0, colon);
    std::string value = line.substr(colon + 1);
    const auto integer = [&]() -> std::optional<std::int64_t> {
      const std::optional<double> v = Words(value).take_number();
      if (!v) return std::nullopt;
      return static_cast<std::int64_t>(std::clamp(*v, -1e9, 1e9));
    };
    if (key == "first frame" || key == "last frame" || key == "step") {
      const std::optional<std::int64_t> v = integer();
      if (!v) return fmt::format("'{}:' has no number", key);
      (key == "first frame" ? out.first : key == "last frame" ? out.last : out.step) = *v;
    } else if (key == "frame intervals") {
      std::replace(value.begin(), value.end(), ',', ' ');
      std::replace(value.begin(), value.end(), '-', ' ');
      Words w(value);
      while (!w.done()) {
        const std::optional<double> a = w.take_number();
        if (!a) return "'frame intervals:' items are 'a-b [step s]' or 'a'";
        std::array<std::int64_t, 3> item{static_cast<std::int64_t>(std::clamp(*a, 0.0, 1e9)), 0, 0};
        const std::optional<double> b = w.take_number();
        item[1] = b ? static_cast<std::int64_t>(std::clamp(*b, 0.0, 1e9)) : item[0];
        if (!w.done() && w.peek() == "step") {
          w.take();
          const std::optional<double> st = w.take_number();
          if (!st) return "'step' in 'frame intervals:' has no number";
          item[2] = static_cast<std::int64_t>(std::clamp(*st, 0.0, 1e9));
        }
        if (!w.done() && (w.peek() == "rotate" || w.peek() == "scale")) {
          w.take();  // the object's motion between frames, not lsys's to draw
          for (int k = 0; k < 3; ++k) w.take();
        }
        out.intervals.push_back(item);
      }
    }
  }
  return "";
}

std::vector<std::uint32_t> frames_of(const Animation& a, std::uint32_t length) {
  const auto clamp = [&](std::int64_t f) { return std::clamp<std::int64_t>(f, 0, length); };
  std::vector<std::uint32_t> out;
  const auto run = [&](std::int64_t first, std::int64_t last, std::int64_t step) {
    first = clamp(first);
    last = last < 0 ? length : clamp(std::max(last, first));
    for (std::int64_t f = first; f <= last; f += std::max<std::int64_t>(step, 1))
      out.push_back(static_cast<std::uint32_t>(f));
  };
  if (a.intervals.empty()) run(a.first, a.last, a.step);
  for (const auto& [first, last, step] : a.intervals) run(first, last, step > 0 ? step : a.step);
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

}  // namespace lsys::cpfg
