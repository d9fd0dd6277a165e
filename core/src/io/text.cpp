// The text readers: XYZ-like tables (.xyz .txt .csv .asc), Leica PTS (point counts, then
// points) and Leica PTX (scans, each a header with its registration matrix, then a grid of
// points with zeros for the missing returns). Fields are separated by blanks, commas or
// semicolons; blank lines and '#' or '//' comments are skipped. An XYZ table's colours are its
// fourth to sixth columns (see PointCloud::rgb). Messages read `path:line: what`.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>

#include <fmt/format.h>

#include "readers.hpp"

namespace lsys::core::io {
namespace {

// The lines of a text file, numbered from 1, without their '\n' or "\r\n".
class Lines {
 public:
  explicit Lines(MappedFile& file) : file_(file), text_(file.bytes()) {
    if (text_.starts_with("\xEF\xBB\xBF")) pos_ = 3;  // a UTF-8 byte order mark
  }

  bool next(std::string_view& line) {
    if (pos_ >= text_.size()) return false;
    const char* start = text_.data() + pos_;
    const auto* newline = static_cast<const char*>(std::memchr(start, '\n', text_.size() - pos_));
    std::size_t length =
        newline != nullptr ? static_cast<std::size_t>(newline - start) : text_.size() - pos_;
    pos_ += length + 1;
    ++number_;
    if (length > 0 && start[length - 1] == '\r') --length;
    line = std::string_view(start, length);
    file_.passed(pos_);
    return true;
  }

  // The next line that is neither blank nor a comment.
  bool next_content(std::string_view& line) {
    while (next(line)) {
      if (!skippable(line)) return true;
    }
    return false;
  }

  std::size_t number() const { return number_; }
  std::size_t bytes_left() const { return pos_ >= text_.size() ? 0 : text_.size() - pos_; }
  const std::string& path() const { return file_.path(); }

  [[noreturn]] void fail_here(const std::string& what) const {
    fail(fmt::format("{}:{}: {}", file_.path(), number_, what));
  }

 private:
  static bool skippable(std::string_view line) {
    std::size_t i = line.find_first_not_of(" \t");
    if (i == std::string_view::npos) return true;
    return line[i] == '#' || line.substr(i, 2) == "//";
  }

  MappedFile& file_;
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t number_ = 0;
};

bool is_blank(char c) {
  return c == ' ' || c == '\t';
}

struct Numbers {
  int count = 0;      // leading fields that are numbers
  bool text = false;  // a field that is not a number stopped the count
};

// Up to `max` leading numeric fields of `line`, into `out`.
Numbers leading_numbers(std::string_view line, double* out, int max) {
  const char* p = line.data();
  const char* end = p + line.size();
  Numbers n;
  while (n.count < max) {
    while (p != end && is_blank(*p)) ++p;
    if (p == end) break;
    const char* q = parse_number(p, end, out[n.count]);
    if (q == nullptr || (q != end && !is_blank(*q) && *q != ',' && *q != ';')) {
      n.text = true;
      break;
    }
    ++n.count;
    p = q;
    while (p != end && is_blank(*p)) ++p;
    if (p != end && (*p == ',' || *p == ';')) ++p;
  }
  return n;
}

// A line holding one whole number and nothing else (a PTS count, PTX columns and rows).
bool count_line(std::string_view line, std::uint64_t& count) {
  double v[3];
  Numbers n = leading_numbers(line, v, 3);
  if (n.count != 1 || n.text || !(v[0] >= 0 && v[0] <= 9007199254740992.0)) return false;
  if (v[0] != std::floor(v[0])) return false;
  count = static_cast<std::uint64_t>(v[0]);
  return true;
}

// Room for `count` points a header announces, but no more than the bytes left can hold.
void reserve_for(Sink& sink, std::uint64_t count, const Lines& lines, std::size_t already) {
  std::uint64_t fit = std::min<std::uint64_t>(count, lines.bytes_left() / 6 + 1);
  sink.reserve(already + static_cast<std::size_t>(fit));
}

// x y z r g b: the columns of a point with its colour.
constexpr int kColourColumns = 6;
// The full scale of colours written as bytes, 0..255.
constexpr float kByteColour = 255;

}  // namespace

void read_xyz(MappedFile& file, Sink& sink) {
  // Room for as many points as the first megabyte has lines per byte, and a little more.
  std::string_view bytes = file.bytes();
  std::string_view sample = bytes.substr(0, std::size_t{1} << 20);
  auto newlines = static_cast<double>(std::count(sample.begin(), sample.end(), '\n'));
  double per_byte = newlines / static_cast<double>(std::max<std::size_t>(sample.size(), 1));
  sink.reserve(static_cast<std::size_t>(1.05 * per_byte * static_cast<double>(bytes.size())) + 1);

  Lines lines(file);
  std::string_view line;
  std::string first_header;
  bool data = false;
  bool coloured = false;  // the first point decides
  double v[kColourColumns] = {};
  while (lines.next_content(line)) {
    Numbers n = leading_numbers(line, v, coloured || !data ? kColourColumns : 3);
    if (n.count < 3) {
      if (n.text && !data) {  // a header line
        if (std::any_of(line.begin(), line.end(),
                        [](char c) { return is_control(c) && c != '\r'; }))
          lines.fail_here("a control byte: this is a binary file, not an x y z text table");
        if (first_header.empty()) first_header = quoted(line);
        continue;
      }
      if (n.text) lines.fail_here(fmt::format("expected x y z, found {}", quoted(line)));
      lines.fail_here(
          fmt::format("expected x y z, found {} number{}", n.count, n.count == 1 ? "" : "s"));
    }
    if (!data) coloured = n.count == kColourColumns;
    data = true;
    const Sink::Rgb rgb = {static_cast<float>(v[3]), static_cast<float>(v[4]),
                           static_cast<float>(v[5])};
    const bool has_rgb = n.count == kColourColumns && std::isfinite(v[3]) && std::isfinite(v[4]) &&
                         std::isfinite(v[5]);
    if (const char* why = sink.add({v[0], v[1], v[2]}, has_rgb ? &rgb : nullptr))
      lines.fail_here(why);
  }
  sink.scale_colours(sink.top_colour() > 1 ? kByteColour : 1);
  if (!data && !first_header.empty())
    fail(fmt::format("{}: no line of x y z numbers in {} lines of text (the first: {})",
                     lines.path(), lines.number(), first_header));
}

void read_pts(MappedFile& file, Sink& sink) {
  Lines lines(file);
  std::string_view line;
  std::uint64_t count = 0;  // points the last count line announces
  std::uint64_t seen = 0;   // and of those, read
  std::size_t count_at = 0;
  std::size_t total = 0;
  double v[4];
  while (lines.next_content(line)) {
    if (seen == count) {
      // A file may hold several blocks, each with its count.
      if (count_line(line, count)) {
        seen = 0;
        count_at = lines.number();
        reserve_for(sink, count, lines, total);
        continue;
      }
      if (count_at == 0) {
        lines.fail_here(
            fmt::format("expected the point count of a PTS file, found {}", quoted(line)));
      }
      if (leading_numbers(line, v, 3).count == 3) {
        lines.fail_here(
            fmt::format("more points than the {} that line {} announces", count, count_at));
      }
      lines.fail_here(fmt::format("expected a point count, found {}", quoted(line)));
    }
    const int read = leading_numbers(line, v, 4).count;
    if (read < 3) {
      lines.fail_here(fmt::format("expected point {} of {} (x y z ...), found {}", seen + 1, count,
                                  quoted(line)));
    }
    ++seen;
    ++total;
    // The intensity column of Leica's PTS, -2048 to 2047.
    Sink::Attributes a;
    if (read == 4 && std::isfinite(v[3]))
      a.intensity = static_cast<float>(std::clamp((v[3] + 2048) / 4095, 0.0, 1.0));
    if (const char* why = sink.add({v[0], v[1], v[2]}, nullptr, a)) lines.fail_here(why);
  }
  if (seen < count) {
    lines.fail_here(fmt::format("the file ends after {} of the {} points that line {} announces",
                                seen, count, count_at));
  }
}

void read_ptx(MappedFile& file, Sink& sink) {
  Lines lines(file);
  std::string_view line;
  std::size_t total = 0;
  for (int scan = 1; lines.next_content(line); ++scan) {
    // The next header line, with `width` numbers at least.
    auto numbers = [&](const char* what, double* out, int width) {
      if (!lines.next_content(line)) {
        lines.fail_here(fmt::format("the file ends in the header of scan {}", scan));
      }
      if (leading_numbers(line, out, width).count < width) {
        lines.fail_here(fmt::format("expected {} ({} numbers) in the header of scan {}, found {}",
                                    what, width, scan, quoted(line)));
      }
    };
    std::uint64_t columns = 0, rows = 0;
    if (!count_line(line, columns)) {
      lines.fail_here(
          fmt::format("expected the number of columns of scan {}, found {}", scan, quoted(line)));
    }
    if (!lines.next_content(line) || !count_line(line, rows)) {
      lines.fail_here(fmt::format("expected the number of rows of scan {}", scan));
    }
    // The scanner's position and axes, then the matrix taking a row [x y z 1] to the
    // registered frame (its last row is the translation).
    double scanner[3];
    numbers("the scanner position", scanner, 3);
    for (int r = 0; r < 3; ++r) numbers("a scanner axis", scanner, 3);
    double m[16];
    for (int r = 0; r < 4; ++r) numbers("a row of the transformation matrix", m + 4 * r, 4);
    if (columns > 0 && rows > (std::uint64_t{1} << 53) / columns) {
      lines.fail_here(fmt::format("scan {} has too many points", scan));
    }
    const std::uint64_t points = columns * rows;
    reserve_for(sink, points, lines, total);
    double v[4];
    for (std::uint64_t k = 0; k < points; ++k) {
      if (!lines.next_content(line)) {
        lines.fail_here(
            fmt::format("the file ends after {} of the {} points of scan {}", k, points, scan));
      }
      const int read = leading_numbers(line, v, 4).count;
      if (read < 3) {
        lines.fail_here(
            fmt::format("expected point {} of {} of scan {} (x y z intensity), found {}", k + 1,
                        points, scan, quoted(line)));
      }
      if (v[0] == 0 && v[1] == 0 && v[2] == 0) continue;  // no return
      Eigen::Vector3d p;
      for (int c = 0; c < 3; ++c)
        p[c] = v[0] * m[c] + v[1] * m[4 + c] + v[2] * m[8 + c] + m[12 + c];
      ++total;
      Sink::Attributes a;  // PTX intensities are 0 to 1
      if (read == 4 && std::isfinite(v[3]))
        a.intensity = static_cast<float>(std::clamp(v[3], 0.0, 1.0));
      if (const char* why = sink.add(p, nullptr, a)) lines.fail_here(why);
    }
  }
}

}  // namespace lsys::core::io
