// A position in one logical line of a cpfg file, with the spans of what it reads, and the
// parts of cpfg's syntax that the statements share: modules (one character each, `@` and `?`
// and `~` groups as cpfg's turtle reads them) and expressions (cpfg's operators, precedence
// and functions, written as the .lsys AST means them).
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lsys/compiler/ast.hpp"
#include "lsys/compiler/diagnostics.hpp"
#include "preprocess.hpp"

namespace lsys::cpfg {

class Cursor {
 public:
  Cursor(const MappedText& line, Diagnostics& diagnostics) : line_(line), d_(diagnostics) {}

  bool at_end() {
    skip_blanks();
    return pos_ >= line_.text.size();
  }
  char peek(std::size_t ahead = 0) const {
    return pos_ + ahead < line_.text.size() ? line_.text[pos_ + ahead] : '\0';
  }
  bool looking_at(std::string_view s) {
    skip_blanks();
    return std::string_view(line_.text).substr(pos_).substr(0, s.size()) == s;
  }
  bool eat(std::string_view s) {
    if (!looking_at(s)) return false;
    pos_ += s.size();
    return true;
  }
  // In an expression cpfg's scanner also drops a backslash (a macro body left one there).
  void skip_blanks() {
    while (pos_ < line_.text.size() &&
           (line_.text[pos_] == ' ' || line_.text[pos_] == '\t' || line_.text[pos_] == '\r' ||
            line_.text[pos_] == '\n' || (in_expression_ > 0 && line_.text[pos_] == '\\')))
      ++pos_;
  }
  std::size_t pos() const { return pos_; }
  void advance(std::size_t n) { pos_ += n; }
  std::string_view rest() const { return std::string_view(line_.text).substr(pos_); }

  // The span of bytes [begin, end) of the line: where the first came from, as long as they
  // all come from one stretch of one source line.
  Span span(std::size_t begin, std::size_t end) const;
  Span here() const { return span(pos_, pos_ + 1); }

  // Reports the first error of the line only: what follows a syntax error is not read.
  void error(Span at, std::string message);
  bool failed() const { return failed_; }

  // One module with expression parameters (axiom, successor) or formal names (predecessor,
  // context); nullopt at a character that cannot be a module here.
  std::optional<ast::Module> module();
  std::optional<ast::Pattern> pattern();
  // An expression; `what` names what is expected in messages.
  ast::Expr expression(std::string_view what);
  // A block `{ statement... }` of assignments, expressions, if/else, while and do-while.
  std::vector<ast::Code> block();
  bool keyword(std::string_view word);
  // `[e][e]...`: an array's subscripts (or sizes).
  std::vector<ast::Expr> subscripts();
  // Past a name (letters, digits and '_' from a letter); "" when none starts here.
  std::string word();

 private:
  std::optional<std::pair<std::string, Span>> module_name();
  ast::Expr ternary();
  ast::Expr conditional();
  ast::Expr binary(int level);
  ast::Expr power();
  ast::Expr unary();
  ast::Expr primary();
  ast::Expr call(std::string name, Span at, std::vector<ast::Expr> args);
  std::optional<ast::Code> statement();

  const MappedText& line_;
  Diagnostics& d_;
  std::size_t pos_ = 0;
  bool failed_ = false;
  int depth_ = 0;
  int blocks_ = 0;
  int in_expression_ = 0;
  int nesting_ = 0;
};

}  // namespace lsys::cpfg
