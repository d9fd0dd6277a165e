// The compiler's passes over the flattened statements of a file and its includes. Each pass
// reads what the earlier ones left in the Context and adds to it; each reports every error it
// finds and goes on, so that one run reports all errors of a file.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "cpfg/view.hpp"
#include "lsys/compiler/ast.hpp"
#include "lsys/compiler/compile.hpp"
#include "lsys/compiler/diagnostics.hpp"
#include "lsys/ir/program.hpp"

namespace lsys::passes {

struct ProductionRef {
  const ast::Production* production;
  ast::Section section;
  Span span;
  std::uint32_t lsystem = 0;  // 0, or 1 + its index in Context::sub_lsystems
};

// A cpfg file's L-system after the first: what its own lines set.
struct SubLsystem {
  double number = 0;  // cpfg's id of it: its name read as a number, as '?(n)' names it
  Span at;
  const ast::SymbolList* context_list = nullptr;
  std::uint32_t depth_interpretation = 1, depth_decomposition = 1;
  bool stochastic = false, ring = false;
  std::optional<std::uint64_t> homomorphism_seed;
};

struct Context {
  Context(Diagnostics& d, const CompileOptions& o) : diagnostics(d), options(o) {}
  Diagnostics& diagnostics;
  const CompileOptions& options;

  // cpfg's files: a module name may be used with different numbers of parameters, each
  // count its own module.
  bool cpfg = false;
  // cpfg's Start:, End:, StartEach: and EndEach: blocks (cpfg files only).
  const ast::Blocks* blocks = nullptr;
  // The functions and curves of its view file, for func(id, x) and curveX(id, t).
  const cpfg::ViewData* view = nullptr;

  // load: the statements of the file with includes expanded in place (each file once).
  std::vector<const ast::Statement*> statements;
  bool syntax_errors = false;  // some statements did not parse and are missing
  DeclaredNames unresolved;    // defines whose statements did not parse

  // settings: every value a statement fixes; defines and tables folded to numbers.
  std::string name;
  std::map<std::string, double, std::less<>> defines;
  std::map<std::string, std::uint32_t, std::less<>> tables;  // name -> index in table_values
  std::vector<std::vector<double>> table_values;
  std::vector<std::string> table_names;
  std::vector<std::string> unknown_defines;
  const ast::Axiom* axiom = nullptr;
  Span axiom_span;
  std::uint32_t derivation_length = 0;
  std::uint64_t seed = 0;
  // cpfg: a 'Seed:' line makes the first L-system stochastic; one in its homomorphism seeds the
  // homomorphism's ran().
  bool stochastic = false;
  std::optional<std::uint64_t> homomorphism_seed;
  double angle = 90;
  std::uint32_t depth_interpretation = 1, depth_decomposition = 1;
  std::optional<std::array<double, 4>> tropism;
  const ast::SymbolList* context_list = nullptr;
  std::vector<ProductionRef> productions;
  std::vector<SubLsystem> sub_lsystems;
  double number = 0;  // the first L-system's id (its name read as a number)

  // modules: the arity of every module name (declared or inferred from first use).
  struct Arity {
    std::uint32_t arity;
    Span first;
    bool declared;
  };
  std::map<std::string, Arity, std::less<>> arities;
};

// Functions of expressions: name, IR function, argument count.
struct FunctionInfo {
  std::string_view name;
  ir::Function function;
  std::uint32_t arity;
};
const FunctionInfo* find_function(std::string_view name);
// Whether a call draws a random number or acts (cpfg's srand and printf): it is never folded.
// cpfg's file functions.
inline bool is_file_call(std::string_view name) {
  return name == "fopen" || name == "fprintf" || name == "fscanf" || name == "fclose" ||
         name == "fflush";
}

inline bool has_effect(std::string_view name) {
  return name == "rand" || name == "nrand" || name == "srand" || name == "printf" ||
         name == "func" || name == "tfunc" || name == "curveX" || name == "curveY" ||
         name == "curveZ" || name == "curveGAL" || name == "bran" || name == "biran" ||
         name == "stop" || is_file_call(name);
}

// Evaluates a constant expression over the defines and tables; reports unknown names and
// bad calls. `what` names the statement for "cannot be used in ..." messages.
std::optional<double> fold(const ast::Expr& e, const Context& ctx, std::string_view what);

// The value of a binary operator on constant arguments.
double binary(std::string_view op, double lhs, double rhs);

// Per symbol of `p`, whether contexts skip it under `list` (an ignore: or consider: line, or
// none); in a .lsys file brackets are never skipped.
std::vector<bool> skipped_in_context(const ir::Program& p, const ast::SymbolList* list, bool cpfg);

// The passes, in order.
// settings: needs the statements; fixes name, defines, tables, axiom, lengths, seed, angle,
// depths, tropism, ignore/consider; collects the productions with their sections.
void settings(Context& ctx);
// modules: needs the settings; guarantees one arity per user module name, three parameters
// for every query module, brackets balanced in the axiom and every successor, a predecessor
// that may be rewritten, no '[' in a left context.
void modules(Context& ctx);
// names: needs the modules; guarantees that every name of a condition, successor and
// probability is a formal, a define, a table or a function, with the right argument count,
// and that no production repeats a formal.
void names(Context& ctx);
// Whether the axiom of a cpfg file reads variables or draws (then it is evaluated when the
// derivation starts, after Start:).
bool axiom_reads_state(const Context& ctx);
// probabilities: warns where the constant probabilities of one predecessor (with the same
// contexts and condition) do not sum to 1.
void probabilities(Context& ctx);
// lower: needs every check above to have passed; produces the Program.
ir::Program lower(const Context& ctx);

}  // namespace lsys::passes
