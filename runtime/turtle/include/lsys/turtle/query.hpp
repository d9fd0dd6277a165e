// The answers to the query modules of environmentally-sensitive L-systems (LANGUAGE.md
// "Query modules"): ?P(x, y, z) receives the turtle's position where it stands in the string,
// ?H, ?L and ?U its heading, left and up vectors. The engine asks for them through
// derive::Options::environment, which grow::derive() fills with answer_queries().
#pragma once

#include "lsys/derive/derive.hpp"
#include "lsys/ir/program.hpp"
#include "lsys/turtle/turtle.hpp"

namespace lsys::turtle {

// Whether the program has a query module, so that its strings need answers between steps.
bool has_queries(const ir::Program& program);

// Writes its answer into every query module of `string`: the turtle's state once it has
// read the modules before the query, as interpret() reads them (with `options`' step and
// angle and the program's tropism), after the interpretation rules, applied as
// derive::interpret(program, string, interpretation) applies them, have expanded those modules.
// interpretation.steps is the number of steps made, which keys the rules' random draws as it
// does for interpret() at the end. Builds no geometry; the turtle stops at the last query.
// Throws what interpret() throws for the modules before the last query.
void answer_queries(const ir::Program& program, derive::String& string, const Options& options,
                    const derive::Options& interpretation);

}  // namespace lsys::turtle
