// The one call of the growing pipeline: a program's string after n derivation steps (with
// its decomposition rules, applied by the engine after every step), its interpretation
// rules applied, read by the turtle into geometry. Every caller that wants a grammar's
// geometry (the command line, the extractor's regrowth check, benchmarks, fuzz targets,
// tests) calls grow() rather than chaining the steps.
#pragma once

#include "lsys/derive/derive.hpp"
#include "lsys/ir/program.hpp"
#include "lsys/turtle/geometry.hpp"
#include "lsys/turtle/turtle.hpp"

namespace lsys::grow {

struct Options {
  derive::Options derive;  // derive.steps is n; the turtle is told it for its errors
  turtle::Options turtle;
};

struct Grown {
  geom::Geometry geometry;
  derive::Stats stats;  // of the derivation
};

// Throws what derivation and the turtle throw: core::InputError subclasses for bad input
// and passed limits.
Grown grow(const ir::Program& program, const Options& options);

}  // namespace lsys::grow
