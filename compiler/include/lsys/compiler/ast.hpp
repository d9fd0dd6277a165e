// The abstract syntax tree of a .lsys file, with source spans. Built from the parse tree by
// parse.cpp, checked and lowered by the passes, printed by the canonical printer, and built
// directly by the extractor when it writes a grammar.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <variant>
#include <vector>

#include "lsys/compiler/source.hpp"

namespace lsys::ast {

struct Expr {
  // String: a literal of cpfg's printf (text holds it); .lsys has none.
  enum class Kind : std::uint8_t {
    Number,
    Variable,
    Index,
    Call,
    Unary,
    Binary,
    Conditional,
    String
  };
  Kind kind = Kind::Number;
  Span span;
  double number = 0;  // Number
  std::string
      text;  // Number: as written; Variable/Index/Call: the name; Unary/Binary: the operator
  std::vector<Expr> args;  // Index: [index]; Call: arguments; Unary: [operand]; Binary: [lhs, rhs];
                           // Conditional: [condition, then, else]

  static Expr make_number(double value, Span span = {});
  static Expr make_variable(std::string name, Span span = {});
  static Expr make_binary(std::string op, Expr lhs, Expr rhs);
};

// A module of an axiom or a successor: a name and argument expressions.
struct Module {
  std::string name;
  Span span;
  std::vector<Expr> args;
};

// A module of a predecessor or a context: a name and formal parameter names.
struct Formal {
  std::string name;
  Span span;
};
struct Pattern {
  std::string name;
  Span span;
  std::vector<Formal> formals;
};

enum class Section : std::uint8_t { Productions, Interpretation, Decomposition };

// A statement of cpfg's blocks (`{ x = 1; if (x > 0) { ... } }`); .lsys has none.
struct Code {
  enum class Kind : std::uint8_t { Assign, Evaluate, If, While, Do };
  Kind kind = Kind::Evaluate;
  Span span;
  std::string target;              // Assign: the variable
  std::vector<Expr> target_index;  // Assign: the subscripts of an array's element
  Expr value;  // Assign: the value; Evaluate: the expression; If, While, Do: the test
  std::vector<Code> body, otherwise;  // If: then and else; While, Do: the loop
};

// An array of cpfg's `Define:` block: `array m[2][3] = {1, 2, 3, 4, 5, 6}` (row by row).
struct ArrayDecl {
  std::string name;
  Span span;
  std::vector<Expr> dimensions, values;
};

// cpfg's blocks run once before the derivation (Start:), before and after every step
// (StartEach:, EndEach:) and after the last (End:); its arrays are set before Start:.
struct Blocks {
  std::vector<Code> start, end, start_each, end_each;
  std::vector<ArrayDecl> arrays;
  bool ring = false;  // 'ring lsystem': contexts go on round the string's ends
  bool empty() const {
    return start.empty() && end.empty() && start_each.empty() && end_each.empty() && arrays.empty();
  }
};

// Its rule set is the one of the last section statement before it (productions by default).
struct Production {
  std::vector<Pattern> left;
  Pattern predecessor;
  // cpfg's predecessors of several modules: the modules after the first, which the
  // production consumes with it (.lsys has none).
  std::vector<Pattern> predecessor_rest;
  std::vector<Pattern> right;
  std::optional<Expr> condition;
  // cpfg's blocks: run before the condition is tested, and once the production is chosen.
  std::vector<Code> before, after;
  std::vector<Module> successor;
  std::optional<Expr> probability;
};

struct LsystemName {
  std::string name;
  // cpfg: a further L-system of the file (a sub-L-system, started by '?(n)' and ended by '$')
  // and whether it has a 'ring lsystem' line (the first L-system's is in Blocks::ring).
  bool sub = false;
  bool ring = false;
};
struct Define {
  std::string name;
  Span name_span;
  bool is_table = false;
  std::vector<Expr> values;  // one value, or the table's entries
};
struct DerivationLength {
  Expr value;
};
struct Axiom {
  std::vector<Module> modules;
};
struct Seed {
  Expr value;
};
struct Angle {
  Expr value;
};
struct SymbolList {
  bool consider = false;  // ignore: or consider:
  std::vector<Pattern> symbols;
};
struct ModuleDecl {
  std::vector<Pattern> modules;
};
struct Include {
  std::string path;
  Span path_span;
};
struct SectionStart {
  Section section;
};
struct MaximumDepth {
  Expr value;
};
struct EndLsystem {};
struct Tropism {
  Expr x, y, z, e;
};

using StatementBody =
    std::variant<LsystemName, Define, DerivationLength, Axiom, Seed, Angle, SymbolList, ModuleDecl,
                 Include, SectionStart, MaximumDepth, EndLsystem, Tropism, Production>;

// A line between statements: a comment (its text, without '#') or a blank line.
struct Line {
  bool blank = false;
  std::string comment;
  bool operator==(const Line&) const = default;
};

struct Statement {
  StatementBody body;
  Span span;
  std::vector<Line> lines_before;  // comments and blank lines above it
  std::string comment;             // trailing comment on the same line, without '#'
};

struct File {
  std::vector<Statement> statements;
  Blocks blocks;                     // cpfg's (.lsys has none)
  std::vector<Line> trailing_lines;  // comments and blank lines after the last statement
};

}  // namespace lsys::ast
