// answer_queries(): the turtle walks the string (or its interpretation) up to the last query
// module and writes its state into each query module it passes.
#include "lsys/turtle/query.hpp"

#include <vector>

#include "lsys/ir/turtle_alphabet.hpp"
#include "machine.hpp"

namespace lsys::turtle {

namespace {

// A query module of the string: where its parameters are and what it asks.
struct Query {
  std::uint64_t param;
  ir::TurtleAction action;
};

// The turtle's entry of every symbol that is a query module, null for the others.
std::vector<const ir::TurtleSymbol*> queries_of(const ir::Program& p) {
  std::vector<const ir::TurtleSymbol*> out;
  out.reserve(p.symbols.size());
  for (const ir::Symbol& s : p.symbols) {
    const ir::TurtleSymbol* t = ir::find_turtle_symbol(s.name);
    out.push_back(t && ir::is_query(t->action) ? t : nullptr);
  }
  return out;
}

// The index (in `at`) and the parameters of every query module of `s`.
template <typename Sym>
void find_queries(const ir::Program& p, const std::vector<const ir::TurtleSymbol*>& asks,
                  const derive::ModuleString<Sym>& s, std::vector<std::uint64_t>& at,
                  std::vector<Query>& queries) {
  std::uint64_t param = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const Sym sym = s.symbols[i];
    if (asks[sym] != nullptr) {
      at.push_back(i);
      queries.push_back({param, asks[sym]->action});
    }
    param += p.symbols[sym].arity;
  }
}

// cpfg's turtle starts heading +Y with up +Z; ours heads +Z with up -Y. A cpfg file's queries
// are answered in cpfg's frame, (x, y, z) -> (x, z, -y), as single-precision parameters.
// cpfg's frame has the other handedness: its U is our -U.
void answer(const detail::Turtle& t, const Query& q, double* params, bool cpfg) {
  const geom::Frame& f = t.frame();
  const geom::Vec3& v = q.action == ir::TurtleAction::QueryPosition  ? t.position()
                        : q.action == ir::TurtleAction::QueryHeading ? f.heading
                        : q.action == ir::TurtleAction::QueryLeft    ? f.left
                                                                     : f.up;
  // Adding 0 turns a -0 (a cross product of the frame's zeros) into 0, which prints as one.
  double* x = params + q.param;
  x[0] = v.x() + 0.0;
  x[1] = v.y() + 0.0;
  x[2] = v.z() + 0.0;
  if (cpfg) {  // and cpfg's up vector is our -U
    const double sign = q.action == ir::TurtleAction::QueryUp ? -1 : 1;
    x[0] = static_cast<float>(sign * v.x()) + 0.0;
    x[1] = static_cast<float>(sign * v.z()) + 0.0;
    x[2] = static_cast<float>(-sign * v.y()) + 0.0;
  }
}

// The turtle reads `walked` until every query is answered: query k when it reaches module
// at[k] of `walked` (ascending), into `params`, the parameters of the string asked.
template <typename Sym>
void walk(const ir::Program& p, const Options& o, const derive::ModuleString<Sym>& walked,
          const std::vector<std::uint64_t>& at, const std::vector<Query>& queries, double* params) {
  detail::Turtle t(p, o, detail::Drawing::Skipped);
  std::size_t next = 0;
  const double* args = walked.params.data();
  for (std::size_t j = 0; j < walked.size(); ++j) {
    for (; next < at.size() && at[next] <= j; ++next) answer(t, queries[next], params, p.cpfg);
    if (next == at.size()) return;
    const Sym sym = walked.symbols[j];
    t.module(sym, args, j);
    args += p.symbols[sym].arity;
  }
  for (; next < at.size(); ++next) answer(t, queries[next], params, p.cpfg);
}

template <typename Sym>
void answer_in(const ir::Program& p, derive::String& string, const Options& o,
               const derive::Options& interpretation) {
  derive::ModuleString<Sym>& s = *string.as<Sym>();
  std::vector<std::uint64_t> at;
  std::vector<Query> queries;
  find_queries(p, queries_of(p), s, at, queries);
  if (queries.empty()) return;
  if (p.interpretation.rules.empty()) {
    walk(p, o, s, at, queries, s.params.data());
    return;
  }
  const derive::String interpreted = derive::interpret(p, string, interpretation, at);
  walk(p, o, *interpreted.as<Sym>(), at, queries, s.params.data());
}

}  // namespace

bool has_queries(const ir::Program& p) {
  for (const ir::TurtleSymbol* t : queries_of(p))
    if (t != nullptr) return true;
  return false;
}

void answer_queries(const ir::Program& p, derive::String& string, const Options& o,
                    const derive::Options& interpretation) {
  if (string.as<std::uint8_t>())
    answer_in<std::uint8_t>(p, string, o, interpretation);
  else
    answer_in<std::uint16_t>(p, string, o, interpretation);
}

}  // namespace lsys::turtle
