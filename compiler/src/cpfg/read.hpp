// The cpfg front end: a `.l` file, after our C preprocessor (preprocess.hpp), read as cpfg
// reads it and written as the same AST that the .lsys front end builds, so that the checks,
// the lowering and the printer are shared. What cpfg's reading means and how each construct is
// carried over is in docs/cpfg.md; what is not carried over yet is reported at its line and
// column, never read as something else.
#pragma once

#include "lsys/compiler/ast.hpp"
#include "lsys/compiler/diagnostics.hpp"
#include "preprocess.hpp"

namespace lsys::cpfg {

bool blank(char c);                            // a blank of cpfg's lines
std::string_view trimmed(std::string_view s);  // without blanks at either end

// The logical lines of preprocessed text: a newline followed by a tab continues the line, as
// does any newline inside a statement block.
std::vector<MappedText> logical_lines(const MappedText& text);

// The statements of the file's L-systems, each after its LsystemName (a sub-L-system's
// marked as such).
ast::File read(const MappedText& text, Diagnostics& diagnostics);

}  // namespace lsys::cpfg
