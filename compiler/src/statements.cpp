// The lexical layer of the front end: a file's lines → logical statements, comments kept
// beside the statement they belong to and blanked out of its text.
#include <string_view>

#include <tao/pegtl.hpp>

#include "front.hpp"
#include "lsys/grammar/grammar.hpp"

namespace lsys {

namespace {

// Blanks the comment of a line (outside string literals and backquoted module names) and
// returns it.
std::string take_comment(std::string& line) {
  bool in_string = false, in_name = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"' && !in_name) in_string = !in_string;
    if (line[i] == '`' && !in_string) in_name = !in_name;
    if (line[i] == '#' && !in_string && !in_name) {
      std::string comment = line.substr(i + 1);
      for (std::size_t k = i; k < line.size(); ++k) line[k] = ' ';
      // Trailing blanks go, carriage returns of an old line end among them, so that the
      // printer writes what it reads back.
      const std::size_t end = comment.find_last_not_of(" \t\r\v\f");
      comment.erase(end == std::string::npos ? 0 : end + 1);
      if (!comment.empty() && comment.front() == ' ') comment.erase(0, 1);
      return comment.empty() ? std::string(" ") : comment;
    }
  }
  return {};
}

bool blank(std::string_view s) {
  return s.find_first_not_of(" \t\r") == std::string_view::npos;
}

int depth_change(std::string_view s) {
  int d = 0;
  bool in_string = false;
  for (char c : s) {
    if (c == '"') in_string = !in_string;
    if (in_string) continue;
    if (c == '(' || c == '[') ++d;
    if (c == ')' || c == ']') --d;
  }
  return d;
}

// A line that starts a statement of its own is never a continuation line.
bool starts_statement(std::string_view s) {
  if (s.find("->") != std::string_view::npos || s.find("\u2192") != std::string_view::npos)
    return true;
  std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return false;
  tao::pegtl::memory_input in(s.data() + b, s.size() - b, "");
  return tao::pegtl::parse<grammar::statement_keyword>(in);
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.back() = ' ';
    lines.push_back(std::move(line));
    if (end == text.size()) break;
    begin = end + 1;
  }
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
}

// A comment as the AST keeps it: " " stands for an empty comment ("#" alone).
std::string comment_text(const std::string& comment) {
  return comment == " " ? "" : comment;
}

}  // namespace

void split_statements(const std::string& text, ParsedFile& out) {
  std::vector<std::string> lines = split_lines(text);

  // Comments and blank lines since the last statement. Blank lines at the start of the
  // file and repeated blank lines are dropped.
  std::vector<ast::Line> pending;
  bool seen_anything = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string line = lines[i];
    std::string comment = take_comment(line);
    if (blank(line)) {
      if (!comment.empty()) {
        pending.push_back(ast::Line{false, comment_text(comment)});
        seen_anything = true;
      } else if (seen_anything && (pending.empty() || !pending.back().blank)) {
        pending.push_back(ast::Line{true, {}});
      }
      continue;
    }
    seen_anything = true;
    LogicalStatement st;
    st.first_line = static_cast<std::uint32_t>(i + 1);
    st.lines_before = std::move(pending);
    pending.clear();
    st.comment = comment_text(comment);
    st.text = line;
    int depth = depth_change(line);
    while (depth > 0 && i + 1 < lines.size()) {
      std::string next = lines[i + 1];
      std::string next_comment = take_comment(next);
      if (starts_statement(next)) break;
      ++i;
      if (!next_comment.empty())
        st.lines_before.push_back(ast::Line{false, comment_text(next_comment)});
      st.text += '\n';
      st.text += next;
      depth += depth_change(next);
    }
    out.statements.push_back(std::move(st));
  }
  while (!pending.empty() && pending.back().blank) pending.pop_back();
  out.trailing_lines = std::move(pending);
}

}  // namespace lsys
