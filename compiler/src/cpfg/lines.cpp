#include "read.hpp"

#include <cctype>

namespace lsys::cpfg {

bool blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n';
}

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && blank(s.front())) s.remove_prefix(1);
  while (!s.empty() && blank(s.back())) s.remove_suffix(1);
  return s;
}

namespace {

// The keywords after which cpfg reads modules, not an expression: their colon does not start
// one.
bool symbol_keyword(std::string_view word) {
  for (std::string_view k :
       {"axiom", "Axiom", "ignore", "Ignore", "consider", "Consider", "lsystem", "Lsystem"})
    if (word == k) return true;
  return false;
}

}  // namespace

std::vector<MappedText> logical_lines(const MappedText& text) {
  std::vector<MappedText> lines(1);
  bool expression = false;
  int nesting = 0, block = 0;
  const std::string& t = text.text;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    MappedText& line = lines.back();
    if (c == '\n') {
      if (block > 0 || (i + 1 < t.size() && t[i + 1] == '\t')) {
        line.append(' ', text.origin[i]);
        continue;
      }
      lines.emplace_back();
      expression = false;
      nesting = 0;
      continue;
    }
    line.append(c, text.origin[i]);
    if (expression && c == '"') {
      // A string (printf's format) runs to the next quote on its line.
      while (i + 1 < t.size() && t[i + 1] != '\n') {
        ++i;
        line.append(t[i], text.origin[i]);
        if (t[i] == '"') break;
      }
      continue;
    }
    if (!expression) {
      if (c == '(') {
        expression = true;
        nesting = 1;
      } else if (c == ':' && !symbol_keyword(trimmed(
                                 std::string_view(line.text).substr(0, line.text.size() - 1)))) {
        expression = true;
        nesting = 1;
      }
      continue;
    }
    if (c == '(') ++nesting;
    if (c == ')' && --nesting == 0) expression = false;
    if (c == '{') ++block;
    if (c == '}' && block > 0) --block;
    if (c == '>' && line.text.size() >= 3 &&
        (line.text.compare(line.text.size() - 3, 3, "-->") == 0 ||
         line.text.compare(line.text.size() - 3, 3, "-o>") == 0))
      expression = false;
  }
  return lines;
}

}  // namespace lsys::cpfg
