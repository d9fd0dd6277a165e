// Diagnostics: user errors and warnings with a position, collected so that every error of a
// file is reported, and rendered as `file:line:col: error: message`, the source line and a
// caret. Internal errors are a different type (core::InternalError) and never reach this sink.
#pragma once

#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include "lsys/compiler/source.hpp"

namespace lsys {

enum class Severity { Error, Warning };

struct Diagnostic {
  Severity severity = Severity::Error;
  Span span;
  std::string message;
};

class Diagnostics {
 public:
  void error(Span span, std::string message);
  void warning(Span span, std::string message);
  bool has_errors() const { return errors_ > 0; }
  std::size_t error_count() const { return errors_; }
  const std::vector<Diagnostic>& all() const { return list_; }
  // Sorted by file, line and column, each rendered with its source line and caret.
  void render(std::ostream& out, const SourceSet& sources) const;

 private:
  std::vector<Diagnostic> list_;
  std::size_t errors_ = 0;
};

std::string format_diagnostic(const Diagnostic& d, const SourceSet& sources);

}  // namespace lsys
