// The one call of the growing pipeline: a program's string after n derivation steps (with
// its decomposition rules, applied by the engine after every step, and its query modules
// answered by the turtle before every step and after the last), its interpretation rules
// applied, read by the turtle into geometry. Every caller that wants a grammar's geometry
// (the command line, the extractor's regrowth check, benchmarks, fuzz targets, tests) calls
// grow() rather than chaining the steps; every caller that wants its string calls derive().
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

// The derived string. A program with query modules has them answered by a turtle with
// options.turtle (which derive.environment is set to ask); any other is derived exactly as
// derive::derive() derives it, never interpreted on the way.
derive::Result derive(const ir::Program& program, const Options& options);

// Throws what derivation and the turtle throw: core::InputError subclasses for bad input
// and passed limits.
Grown grow(const ir::Program& program, const Options& options);

}  // namespace lsys::grow
