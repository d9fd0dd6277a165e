// The Program IR: what the compiler hands to the runtime. Plain data, no parse tree, no AST.
// Symbols are (name, arity) pairs numbered densely; expressions are stack bytecode; rules are
// grouped by predecessor symbol per rule set.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lsys/ir/cpfg_view.hpp"

namespace lsys::ir {

using SymbolId = std::uint32_t;
inline constexpr SymbolId kNoSymbol = 0xffffffffu;

struct Symbol {
  std::string name;
  std::uint32_t arity = 0;
};

enum class Op : std::uint8_t {
  Const,   // push constants[arg]
  Formal,  // push formals[arg]
  Neg,
  Not,
  Add,
  Sub,
  Mul,
  Div,
  Mod,
  Pow,
  Lt,
  Le,
  Gt,
  Ge,
  Eq,
  Ne,
  Truth,        // replace top with (top != 0)
  Jump,         // pc = arg
  JumpIfFalse,  // pop; if zero, pc = arg
  Index,        // pop i; push tables[arg][i] (error when out of range)
  Call,         // apply function arg (a Function) to its operands on the stack
  Rand,         // pop b, a; push uniform draw in [a, b)
  NRand,        // pop sd, mean; push normal draw
  // cpfg's variables and statements:
  Var,        // push variables[arg]
  SetVar,     // pop into variables[arg]
  Pop,        // drop the top
  SetFormal,  // pop into formals[arg] (cpfg assigns to a production's parameters)
  SRand,      // pop x: cpfg's srand(x), restarting ran() and nran(); push 0
  Print,      // cpfg's printf: pop arg & 31 values, print them by format strings[arg >> 5]; push 0
  Func,       // cpfg's func(id, x): pop x, id; push the value of functions[id - 1] at x
  Curve,      // cpfg's curveX/Y/Z(id, t) (arg 0, 1, 2: pop t, id) and curveGAL(id) (arg 3)
  Draw,       // cpfg's bran(a, b) (arg 0) and biran(n, p) (arg 1): pop the two, push a draw
  VarAt,      // pop k: push variables[arg + k] (an array's element; k in range)
  SetVarAt,   // pop value, k: variables[arg + k] = value
  // cpfg's files: fopen(strings[arg], strings[arg + 1]) pushes a file (-1 when it cannot be
  // opened); fprintf pops arg & 31 values and the file, prints by strings[arg >> 5], pushes 0;
  // fclose (arg 0) and fflush (arg 1) pop the file, push 0; fscanf pops the file, reads by
  // scans[arg] into its variables, pushes how many it read (-1 at the end of the file).
  FileOpen,
  FilePrint,
  FileClose,
  FileScan,
  // cpfg's stop(x): x stays on the stack; where cpfg's window draws (cpfg_window), the
  // derivation ends after the step that called it (cpfg -g goes on).
  Stop,
};

enum class Function : std::uint8_t {
  Sin,
  Cos,
  Tan,
  Asin,
  Acos,
  Atan,
  Atan2,
  Sqrt,
  Exp,
  Log,
  Abs,
  Floor,
  Ceil,
  Min,
  Max,
  Clamp
};

// The value of a function; the compiler folds with it and the runtime evaluates with it.
inline double apply(ir::Function f, const double* a) {
  switch (f) {
    case ir::Function::Sin: return std::sin(a[0]);
    case ir::Function::Cos: return std::cos(a[0]);
    case ir::Function::Tan: return std::tan(a[0]);
    case ir::Function::Asin: return std::asin(a[0]);
    case ir::Function::Acos: return std::acos(a[0]);
    case ir::Function::Atan: return std::atan(a[0]);
    case ir::Function::Atan2: return std::atan2(a[0], a[1]);
    case ir::Function::Sqrt: return std::sqrt(a[0]);
    case ir::Function::Exp: return std::exp(a[0]);
    case ir::Function::Log: return std::log(a[0]);
    case ir::Function::Abs: return std::fabs(a[0]);
    case ir::Function::Floor: return std::floor(a[0]);
    case ir::Function::Ceil: return std::ceil(a[0]);
    case ir::Function::Min: return std::fmin(a[0], a[1]);
    case ir::Function::Max: return std::fmax(a[0], a[1]);
    case ir::Function::Clamp: return std::fmin(std::fmax(a[0], a[1]), a[2]);
  }
  return 0;
}

struct Instr {
  Op op;
  std::uint32_t arg = 0;
};

// An expression is the code range [begin, end) and needs a stack of `stack` values.
struct Expr {
  std::uint32_t begin = 0, end = 0;
  std::uint32_t stack = 0;
  bool uses_random = false;
};
inline constexpr std::uint32_t kNoExpr = 0xffffffffu;

// One module of a successor: its symbol and, for each parameter, an expression.
struct SuccessorModule {
  SymbolId symbol;
  std::vector<std::uint32_t> args;  // expression ids
};

struct Rule {
  SymbolId predecessor = kNoSymbol;
  // A cpfg predecessor of several modules: the modules after the first (empty in .lsys).
  std::vector<SymbolId> predecessor_rest;
  // Left context in source order; right context in source order, may hold '[' and ']'.
  std::vector<SymbolId> left, right;
  // Formal slots: left context formals first, then the predecessor's (all its modules'), then
  // the right context's,
  // each in source order.
  std::uint32_t formal_count = 0;
  std::uint32_t condition = kNoExpr;
  std::uint32_t probability = kNoExpr;
  // cpfg's blocks, run for their effect on the variables: before the condition is tested, and
  // once the production is chosen (before its successor's parameters).
  std::uint32_t before = kNoExpr, after = kNoExpr;
  std::vector<SuccessorModule> successor;
  std::uint32_t line = 0;  // source line, for messages
  // The cpfg L-system it belongs to: 0 (the first), or 1 + its index in
  // Program::sub_lsystems; it rewrites only the modules of that L-system.
  std::uint32_t lsystem = 0;
};

struct RuleSet {
  std::vector<Rule> rules;                            // source order
  std::vector<std::vector<std::uint32_t>> by_symbol;  // symbol -> rule indices, source order
  std::uint32_t maximum_depth = 1;
};

// A function of a cpfg object (a .func file or an item of a .fset gallery, named in its view
// file): a cubic B-spline through control points (multiplicities expanded), read as y at a
// given x; `samples` above 2 is the size of the table it is read from (else it is searched).
struct CpfgFunction {
  std::vector<double> x, y;
  std::int32_t samples = 0;
};

// A curve of a cpfg object (`curve: FILE [samples]` in its view file): control points
// (multiplicities expanded) of a cubic B-spline, or of Bezier segments, read by arc length
// from a table of `samples` points.
struct CpfgCurve {
  enum class Type : std::uint8_t { BSpline, Endpoint, Closed, Phantom, Bezier };
  std::vector<std::array<double, 3>> points;
  Type type = Type::BSpline;
  std::uint32_t samples = 100;
};

// A cpfg file's L-system after the first (a sub-L-system): the modules between '?(number, s)'
// and the matching '$' of a string are rewritten by its rules, with its own settings.
struct SubLsystem {
  double number = 0;
  std::vector<bool> skipped_in_context;  // per symbol
  std::optional<std::uint64_t> homomorphism_seed;
  std::uint32_t depth_decomposition = 1, depth_interpretation = 1;
  bool stochastic = false, ring = false;
};

struct Program {
  std::string name;
  std::vector<Symbol> symbols;
  std::vector<double> constants;
  std::vector<Instr> code;
  std::vector<Expr> exprs;
  std::vector<std::vector<double>> tables;
  std::vector<std::string> table_names;

  RuleSet productions, decomposition, interpretation;

  std::vector<SymbolId> axiom;
  std::vector<double> axiom_params;

  std::uint32_t derivation_length = 0;
  std::uint64_t seed = 0;
  double angle = 90;
  std::vector<bool> skipped_in_context;  // per symbol: ignored (or not considered)
  bool has_tropism = false;
  std::array<double, 3> tropism{0, 0, -1};
  double tropism_strength = 0;

  SymbolId left_bracket = kNoSymbol, right_bracket = kNoSymbol, cut = kNoSymbol;

  // A cpfg file, derived as cpfg derives it (runtime/derive/src/cpfg.cpp): left to right, one
  // module after the other, parameters kept in single precision, cpfg's random sequences;
  // skipped_in_context may then hold the brackets. `stochastic` (a 'Seed:' line) makes cpfg
  // draw among the applicable productions at every position of the string.
  bool cpfg = false;
  bool stochastic = false;
  bool ring = false;  // 'ring lsystem': contexts go on round the string's ends
  // A 'Seed:' line in the homomorphism: its ran() draws from a sequence of its own, seeded
  // so at every interpretation, once a production of it is chosen (conditions draw from the
  // derivation's).
  std::optional<std::uint64_t> homomorphism_seed;
  // cpfg's variables (all 0 at the start), its blocks (kNoExpr when absent), the variables
  // that hold the step number and the derivation length (kNoVariable when absent), and the
  // axiom's parameters when they read variables (one expression each, evaluated after start).
  std::vector<std::string> variables;
  std::uint32_t start = kNoExpr, end = kNoExpr, start_each = kNoExpr, end_each = kNoExpr;
  std::uint32_t arrays = kNoExpr;  // sets the arrays' values, before start
  std::uint32_t step_variable = kNoExpr, length_variable = kNoExpr;
  std::vector<std::uint32_t> axiom_exprs;
  std::vector<std::string> strings;  // printf's formats, fopen's names and modes
  struct Scan {
    std::uint32_t format;                // into strings
    std::vector<std::uint32_t> targets;  // the variables fscanf reads into, in order
    // Per target, whether it is an array's element: its offset from the target (the array's
    // first variable) is on the stack, the targets' offsets in order above the file.
    std::vector<bool> element;
  };
  std::vector<Scan> scans;
  std::string source_folder;  // a cpfg file's folder: where fopen(NAME, "r") reads
  std::vector<CpfgFunction> functions;
  std::vector<CpfgCurve> curves;
  CpfgView view;             // what the view file and its companions tell the turtle
  bool cpfg_window = false;  // compiled as cpfg's window reads the file (CompileOptions)
  double number = 0;         // a cpfg file's id of its first L-system
  std::vector<SubLsystem> sub_lsystems;

  SymbolId find(const std::string& symbol_name, std::uint32_t arity) const {
    for (SymbolId s = 0; s < symbols.size(); ++s)
      if (symbols[s].arity == arity && symbols[s].name == symbol_name) return s;
    return kNoSymbol;
  }
};

}  // namespace lsys::ir
