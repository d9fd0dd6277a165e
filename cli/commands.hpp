// The subcommands of `lsys`, one file each: the file declares the command's options, registers
// its flags and runs it (see common.hpp's Command). Each holds no logic of its own beyond
// composing library calls.
#pragma once

#include <vector>

#include "common.hpp"

namespace lsys::cli {

Command make_derive();
Command make_check();
Command make_fmt();
Command make_mesh();
Command make_render();
Command make_scan();
Command make_extract();
Command make_compare();
Command make_demo();
Command make_convert();

// Every subcommand, in the order of `lsys --help`.
inline std::vector<Command> commands() {
  return {make_derive(), make_check(),   make_fmt(),     make_mesh(), make_render(),
          make_scan(),   make_extract(), make_compare(), make_demo(), make_convert()};
}

}  // namespace lsys::cli
