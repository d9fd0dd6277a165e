#include "lsys/compiler/diagnostics.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "lsys/core/error.hpp"

namespace lsys {

void Diagnostics::error(Span span, std::string message) {
  list_.push_back({Severity::Error, span, std::move(message)});
  ++errors_;
}

void Diagnostics::warning(Span span, std::string message) {
  list_.push_back({Severity::Warning, span, std::move(message)});
}

std::string format_diagnostic(const Diagnostic& d, const SourceSet& sources) {
  const SourceFile& f = sources.file(d.span.file);
  const char* kind = d.severity == Severity::Error ? "error" : "warning";
  std::string out =
      fmt::format("{}:{}:{}: {}: {}\n", f.path, d.span.line, d.span.column, kind, d.message);
  if (d.span.line == 0) return out;
  // A long line is shown as a window around the column, marked "..." where it is cut.
  constexpr std::size_t kWidth = 100, kBefore = 40;
  std::string_view line = f.line(d.span.line);
  const std::size_t column = d.span.column > 0 ? d.span.column - 1 : 0;
  std::size_t first = 0;
  if (line.size() > kWidth && column > kBefore) first = std::min(column, line.size()) - kBefore;
  std::string_view shown = line.substr(first, kWidth);
  const std::string before = first > 0 ? "..." : "";
  out += "  " + before;
  // Control characters (a binary file) are shown as '?'; tabs are kept so that the caret
  // lines up under the source line.
  for (char c : shown) out += core::is_control(c) ? '?' : c;
  if (first + shown.size() < line.size()) out += "...";
  out += "\n  " + std::string(before.size(), ' ');
  for (std::size_t i = first; i < column && i < first + shown.size(); ++i)
    out += line[i] == '\t' ? '\t' : ' ';
  out += '^';
  // The tildes stop at the end of what is shown.
  const std::size_t end = first + shown.size();
  std::size_t room = column < end ? end - column - 1 : 0;
  if (d.span.length > 1) out += std::string(std::min<std::size_t>(d.span.length - 1, room), '~');
  out += '\n';
  return out;
}

void Diagnostics::render(std::ostream& out, const SourceSet& sources) const {
  std::vector<const Diagnostic*> sorted;
  for (const auto& d : list_) sorted.push_back(&d);
  std::stable_sort(sorted.begin(), sorted.end(), [](const Diagnostic* a, const Diagnostic* b) {
    if (a->span.file != b->span.file) return a->span.file < b->span.file;
    if (a->span.line != b->span.line) return a->span.line < b->span.line;
    return a->span.column < b->span.column;
  });
  for (const Diagnostic* d : sorted) out << format_diagnostic(*d, sources);
}

}  // namespace lsys
