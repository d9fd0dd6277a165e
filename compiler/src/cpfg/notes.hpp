// What of a cpfg file lsys reads but leaves out, said once each at its first use: the
// environment queries no program answers, and (where the file is drawn) the drawing commands
// the turtle does not draw.
#pragma once

#include "lsys/compiler/ast.hpp"
#include "lsys/compiler/diagnostics.hpp"

namespace lsys::cpfg {

void note_left_out(const ast::File& file, bool drawn, Diagnostics& diagnostics);

}  // namespace lsys::cpfg
