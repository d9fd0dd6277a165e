#include "lsys/grow/grow.hpp"

#include "lsys/turtle/query.hpp"

namespace lsys::grow {

derive::Result derive(const ir::Program& program, const Options& options) {
  if (!turtle::has_queries(program)) return derive::derive(program, options.derive);
  derive::Options d = options.derive;
  d.environment = [&program, &options](derive::String& string, std::uint32_t steps_made) {
    turtle::Options t = options.turtle;
    t.derivation_step = steps_made;
    derive::Options interpretation = options.derive;
    interpretation.steps = steps_made;
    turtle::answer_queries(program, string, t, interpretation);
  };
  return derive::derive(program, d);
}

Grown grow(const ir::Program& program, const Options& options) {
  derive::Result derived = derive(program, options);
  turtle::Options t = options.turtle;
  t.derivation_step = options.derive.steps;
  Grown g;
  g.geometry =
      turtle::interpret(program, derive::interpret(program, derived.string, options.derive), t);
  g.stats = derived.stats;
  return g;
}

}  // namespace lsys::grow
