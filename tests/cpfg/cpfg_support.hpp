// Helpers of the cpfg tests: a cpfg source compiled as `test.l`, derived, and written as cpfg
// writes strings (modules side by side, no blanks), so that expected strings read as cpfg's.
#pragma once

#include <sstream>
#include <string>

#include "support.hpp"

namespace lsys::test {

inline Compilation compile_cpfg(const std::string& source, const CompileOptions& options = {}) {
  return compile_source("test.l", source, options);
}

inline std::string without_blanks(const std::string& text) {
  std::string out;
  for (char c : text)
    if (c != ' ' && c != '\n') out += c;
  return out;
}

// The string after `steps` steps (the file's length when negative), after the homomorphism
// when `interpret` is set.
inline std::string cpfg_text(const std::string& source, int steps = -1, bool interpret = false,
                             const CompileOptions& options = {}) {
  Compilation c = compile_cpfg(source, options);
  INFO(diagnostics_text(c));
  REQUIRE(c.program.has_value());
  const ir::Program& p = *c.program;
  derive::Options o;
  o.steps = steps < 0 ? p.derivation_length : static_cast<std::uint32_t>(steps);
  o.seed = p.seed;
  derive::Result r = derive::derive(p, o);
  std::ostringstream s;
  derive::write_text(s, p, interpret ? derive::interpret(p, r.string, o) : std::move(r.string));
  return without_blanks(s.str());
}

// The first error of a cpfg source as "LINE:COLUMN: MESSAGE", or "" when it has none.
inline std::string first_error(const std::string& source, const CompileOptions& options = {}) {
  Compilation c = compile_cpfg(source, options);
  for (const Diagnostic& d : c.diagnostics.all())
    if (d.severity == Severity::Error)
      return std::to_string(d.span.line) + ":" + std::to_string(d.span.column) + ": " + d.message;
  return "";
}

}  // namespace lsys::test
