// What the diagnostics tests share: the diagnostic a source must yield, and the checks of
// its position, message and rendering as `test.lsys:LINE:COL: error: MESSAGE`, the source
// line and a caret line.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include <fmt/format.h>

#include "lsys/compiler/compile.hpp"
#include "support.hpp"

namespace lsys::test {

using lsys::Compilation;
using lsys::Diagnostic;
using lsys::Severity;

struct Expected {
  const char* source;
  std::uint32_t line, column, length;
  const char* message;
  Severity severity = Severity::Error;
};

inline std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

// What the renderer must print under a source line: the column's offset (tabs kept), '^',
// and '~' under the rest of the token.
inline std::string caret_line(const std::string& source_line, std::uint32_t column,
                              std::uint32_t length) {
  std::string s = "  ";
  for (std::uint32_t i = 1; i < column; ++i)
    s += i - 1 < source_line.size() && source_line[i - 1] == '\t' ? '\t' : ' ';
  s += '^';
  if (length > 1) s += std::string(length - 1, '~');
  return s;
}

// Checks one diagnostic against `e` and its rendering against the source text.
inline void check_diagnostic(const Compilation& c, const Diagnostic& d, const Expected& e,
                             const std::string& path = "test.lsys") {
  CHECK(d.severity == e.severity);
  CHECK(d.span.line == e.line);
  CHECK(d.span.column == e.column);
  CHECK(d.span.length == e.length);
  CHECK(d.message == std::string(e.message));
  std::vector<std::string> src = split_lines(e.source);
  std::string source_line = e.line >= 1 && e.line <= src.size() ? src[e.line - 1] : "";
  if (!source_line.empty() && source_line.back() == '\r') source_line.pop_back();
  std::vector<std::string> r = split_lines(lsys::format_diagnostic(d, c.sources));
  REQUIRE(r.size() == 3);
  CHECK(r[0] == fmt::format("{}:{}:{}: {}: {}", path, e.line, e.column,
                            e.severity == Severity::Error ? "error" : "warning", e.message));
  CHECK(r[1] == "  " + source_line);
  CHECK(r[2] == caret_line(source_line, e.column, e.length));
}

// Compiles `e.source` and checks that it yields exactly the one expected diagnostic, that
// Diagnostics::render prints it as render() does, and that an error leaves no program.
inline void check_only(const Expected& e, const lsys::CompileOptions& options = {}) {
  INFO("source: " << std::string(e.source));
  Compilation c = lsys::compile_source("test.lsys", e.source, options);
  INFO("diagnostics:\n" << diagnostics_text(c));
  REQUIRE(c.diagnostics.all().size() == 1);
  const Diagnostic& d = c.diagnostics.all().front();
  check_diagnostic(c, d, e);
  CHECK(diagnostics_text(c) == lsys::format_diagnostic(d, c.sources));
  if (e.severity == Severity::Error) {
    CHECK(c.diagnostics.has_errors());
    CHECK(c.diagnostics.error_count() == 1);
    CHECK_FALSE(c.program.has_value());
  } else {
    CHECK_FALSE(c.diagnostics.has_errors());
    CHECK(c.program.has_value());
  }
}

inline void check_all(std::initializer_list<Expected> rows) {
  for (const Expected& e : rows) check_only(e);
}

}  // namespace lsys::test
