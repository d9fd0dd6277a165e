#include "lsys/grow/grow.hpp"

namespace lsys::grow {

Grown grow(const ir::Program& program, const Options& options) {
  derive::Result derived = derive::derive(program, options.derive);
  turtle::Options t = options.turtle;
  t.derivation_step = options.derive.steps;
  Grown g;
  g.geometry =
      turtle::interpret(program, derive::interpret(program, derived.string, options.derive), t);
  g.stats = derived.stats;
  return g;
}

}  // namespace lsys::grow
