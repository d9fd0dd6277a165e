// The front end's three layers share these: the lexical layer (statements.cpp) splits a file
// into logical statements, the syntactic layer (parse.cpp) gives each a PEGTL parse tree or
// reports its syntax error, and the AST builder (build.cpp) turns the trees into the AST.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <tao/pegtl/contrib/parse_tree.hpp>

#include "lsys/compiler/ast.hpp"
#include "lsys/compiler/parse.hpp"

namespace lsys {

namespace pt = tao::pegtl::parse_tree;

// One statement as the lexical layer hands it to PEGTL: its lines with comments blanked out.
struct LogicalStatement {
  std::uint32_t first_line = 0;
  std::string text;
  std::vector<ast::Line> lines_before;
  std::string comment;
  std::unique_ptr<pt::node> tree;  // null when the statement did not parse
};

struct ParsedFile {
  std::uint32_t file = 0;
  // The file name the parse trees' nodes refer to (a node keeps a view of its input's
  // source name, so the name must live as long as the trees, not as the input).
  std::string source_name;
  std::vector<LogicalStatement> statements;
  std::vector<ast::Line> trailing_lines;
  DeclaredNames failed_defines;  // names of define statements that did not parse
};

// The lexical layer: the statements of `text` (a file without NUL bytes), each with the
// comments and blank lines above it, and the comment lines after the last one. A statement
// goes on over the next lines while a '(' or '[' is open, unless a line starts a statement
// of its own.
void split_statements(const std::string& text, ParsedFile& out);

}  // namespace lsys
