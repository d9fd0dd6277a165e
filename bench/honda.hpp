// Honda's tree (examples/fig2-06-honda.lsys) derived to n steps and read by the turtle: the
// real-grammar case of the geometry benchmarks.
#pragma once

#include <stdexcept>
#include <string>

#include "lsys/compiler/compile.hpp"
#include "lsys/grow/grow.hpp"

inline lsys::geom::Geometry honda_geometry(std::uint32_t n) {
  lsys::Compilation c = lsys::compile_file(std::string(LSYS_EXAMPLES_DIR) + "/fig2-06-honda.lsys");
  if (!c.program) throw std::runtime_error("fig2-06-honda.lsys does not compile");
  lsys::grow::Options o;
  o.derive.steps = n;
  o.turtle.width_scale = 0.02;  // the example's widths are in pixels of ABOP's drawing
  return lsys::grow::grow(*c.program, o).geometry;
}
