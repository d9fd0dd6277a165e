// Every diagnostic the compiler can emit for a source's text: one failing source each, with
// the exact position, length and message (each worked out from the source text), and its
// rendering (expected_diagnostics.hpp). source_diagnostics_test.cpp holds the diagnostics of
// whole files: several errors at once, includes, -D names, limits and odd bytes.
#include <string>

#include <doctest/doctest.h>

#include "expected_diagnostics.hpp"

using namespace lsys::test;

// ---------------------------------------------------------------------------------------
// Syntax errors: every message of grammar/include/lsys/grammar/errors.hpp. The column is
// where the rule failed; "found 'x'" names the token there (its length is the span's).
TEST_CASE("diagnostics: syntax errors of expressions") {
  check_all({
      // expr_required: '(' then no expression.
      {"define x = ()", 1, 13, 1, "expected an expression, found ')'"},
      {"axiom: F(1, )", 1, 13, 1, "expected an expression, found ')'"},
      // close_paren; at the end of the statement the message says which '(' is open.
      {"define x = (1 2)", 1, 15, 1, "expected ')', found '2'"},
      {"define x = (1", 1, 14, 0,
       "expected ')' to close '(' at line 1, column 12, found the end of the statement"},
      {"axiom: F(1,\n  (2", 2, 5, 0,
       "expected ')' to close '(' at line 2, column 3, found the end of the statement"},
      // close_table_index
      {"define T = [1]\ndefine y = T[0 1]", 2, 16, 1,
       "expected ']' after the table index, found '1'"},
      // ternary_colon
      {"define y = 1 ? 2 3", 1, 18, 1, "expected ':' in the conditional expression, found '3'"},
      // unary_required: after '^', '*', '/', '%', unary '-' and '!'.
      {"define y = 2^", 1, 14, 0, "expected an operand, found the end of the statement"},
      {"define y = 3*)", 1, 14, 1, "expected an operand, found ')'"},
      {"define y = -", 1, 13, 0, "expected an operand, found the end of the statement"},
      {"define y = ! ", 1, 14, 0, "expected an operand, found the end of the statement"},
      // product_required: after '+' or '-'.
      {"define y = 1 +", 1, 15, 0,
       "expected an operand after the operator, found the end of the statement"},
      {"axiom: F(1-)", 1, 12, 1, "expected an operand after the operator, found ')'"},
      // sum_required: after a comparison.
      {"define y = 1 <", 1, 15, 0,
       "expected an operand after the comparison, found the end of the statement"},
      {"define y = 1 >= ,", 1, 17, 1, "expected an operand after the comparison, found ','"},
      // relation_required: after == or !=.
      {"define y = 1 ==", 1, 16, 0,
       "expected an operand after the equality operator, found the end of the statement"},
      // equality_required: after &&.
      {"define y = 1 &&", 1, 16, 0,
       "expected an operand after '&&', found the end of the statement"},
      // conjunction_required: after ||.
      {"define y = 1 ||", 1, 16, 0,
       "expected an operand after '||', found the end of the statement"},
  });
}

TEST_CASE("diagnostics: syntax errors of productions and statements") {
  check_all({
      // formal_required
      {"A(x, 1) --> B", 1, 6, 1, "expected a parameter name, found '1'"},
      // pattern_required: '<' and '>' must be followed by a context (the arrow here).
      {"A < --> B", 1, 5, 3, "expected a module, found '-->'"},
      {"A > --> B", 1, 5, 3, "expected a module, found '-->'"},
      // arrow_required
      {"A : x > 1 B", 1, 11, 1, "expected '-->', found 'B'"},
      {"A B", 1, 4, 0, "expected '-->', found the end of the statement"},
      // statement_colon
      {"axiom F", 1, 7, 1, "expected ':', found 'F'"},
      {"derivation length 3", 1, 19, 1, "expected ':', found '3'"},
      // name_required
      {"lsystem: -3", 1, 10, 1, "expected a name or a number, found '-'"},
      {"define 3 = 4", 1, 8, 1, "expected a name, found '3'"},
      // equals
      {"define x 3", 1, 10, 1, "expected '=', found '3'"},
      // table_close
      {"define T = [1 2]", 1, 15, 1, "expected ']' to close the table, found '2'"},
      // define_value_required
      {"define x = ,", 1, 12, 1, "expected a value or a table, found ','"},
      // symbol_list_required
      {"ignore: 3", 1, 9, 1, "expected module names, found '3'"},
      {"consider:", 1, 10, 0, "expected module names, found the end of the statement"},
      // query_letter: '?' starts a query module, ?P ?H ?L or ?U.
      {"axiom: A ?X(1, 2, 3)", 1, 11, 1,
       "expected P, H, L or U after '?' (a query module), found 'X'"},
      {"A > ?(x) --> B", 1, 6, 1, "expected P, H, L or U after '?' (a query module), found '('"},
      // declared_module_required
      {"module Ab, 3", 1, 12, 1, "expected a module name, found '3'"},
      // string_close
      {"include \"abc", 1, 13, 0,
       "expected '\"' to close the string, found the end of the statement"},
      // string_required
      {"include abc", 1, 9, 3, "expected a quoted file name, found 'abc'"},
      // tropism_value_required
      {"tropism: 0 0 *, 1", 1, 14, 1, "expected a number, found '*'"},
      // tropism_separator
      {"tropism: 0", 1, 11, 0, "expected 'tropism: X Y Z, E', found the end of the statement"},
      {"tropism: 0;1, 2", 1, 11, 1, "expected 'tropism: X Y Z, E', found ';'"},
      // tropism_comma
      {"tropism: 0 0 -1 0.2", 1, 17, 3, "expected ',' before the tropism strength, found '0.2'"},
      // statement: nothing of the language starts with '='.
      {"= 3", 1, 1, 1, "expected a statement or a production, found '='"},
      {"axiom: F\n: x", 2, 1, 1, "expected a statement or a production, found ':'"},
      // end_of_statement ("unexpected text after the statement", reported with the token).
      {"axiom: F )", 1, 10, 1, "unexpected ')'"},
      {"lsystem: a b", 1, 12, 1, "unexpected 'b'"},
  });
}

TEST_CASE("diagnostics: a statement that does not parse does not cascade") {
  // The define of 'a' did not parse: its uses are not reported again, and a file whose
  // axiom did not parse is not said to have none.
  check_only(
      {"define a = (1 2)\naxiom: F(a)\nA --> B(a + 1)", 1, 15, 1, "expected ')', found '2'"});
  check_only(
      {"define T = [1 2]\naxiom: F(T[0])", 1, 15, 1, "expected ']' to close the table, found '2'"});
  check_only({"axiom F", 1, 7, 1, "expected ':', found 'F'"});
  // "F2" loses the axiom's only module: the axiom is not reported as empty.
  check_only(
      {"axiom: F2", 1, 9, 1,
       "'2' cannot start a module name in 'F2' (declare multi-letter modules with 'module')"});
}

TEST_CASE("diagnostics: a line that does not parse is never silently dropped") {
  // PEGTL's parse tree did not raise the messages of unselected inner rules, so a statement
  // whose alternatives all failed was skipped without a word.
  Compilation c = lsys::compile_source("test.lsys", "axiom: F\n= 3\nF --> G\n");
  REQUIRE(c.diagnostics.all().size() == 1);
  CHECK(c.diagnostics.all()[0].span.line == 2);
  CHECK_FALSE(c.program.has_value());
}

TEST_CASE("diagnostics: errors of the AST builder") {
  check_all({
      {"axiom: F2", 1, 9, 1,
       "'2' cannot start a module name in 'F2' (declare multi-letter modules with 'module')"},
      {"axiom: F\nA_b --> C", 2, 2, 1,
       "'_' cannot start a module name in 'A_b' (declare multi-letter modules with 'module')"},
      // '*' stands for an empty context, not for a predecessor; the span is the production.
      {"axiom: F\n* --> F", 2, 1, 7, "expected a predecessor module"},
      {"axiom: F\nA < * --> F", 2, 1, 11, "expected a predecessor module"},
      // A predecessor of two (three) modules, at the second module.
      {"axiom: F\nAB --> C", 2, 2, 1, "the predecessor must be one module, found 2"},
      {"axiom: F\nA < BC(x) > D --> C", 2, 6, 1, "the predecessor must be one module, found 2"},
      {"axiom: F\nFFF --> C", 2, 2, 1, "the predecessor must be one module, found 3"},
  });
}

// ---------------------------------------------------------------------------------------
// Settings: whole numbers, duplicates, built-in names, incompatible statements.
TEST_CASE("diagnostics: statement values") {
  check_all({
      {"derivation length: 2.5\naxiom: F", 1, 20, 3,
       "the derivation length must be a whole number from 0 to 1000000000, found 2.5"},
      {"derivation length: 1e10\naxiom: F", 1, 20, 4,
       "the derivation length must be a whole number from 0 to 1000000000, found 10000000000"},
      {"seed: 0.5\naxiom: F", 1, 7, 3,
       "the seed must be a whole number from 0 to 9007199254740992, found 0.5"},
      // The span of a unary minus is the operator.
      {"seed: -1\naxiom: F", 1, 7, 1,
       "the seed must be a whole number from 0 to 9007199254740992, found -1"},
      {"interpretation:\nmaximum depth: 0\naxiom: F", 2, 16, 1,
       "the maximum depth must be a whole number from 1 to 1000000, found 0"},
      {"decomposition:\nmaximum depth: 1.5\naxiom: F", 2, 16, 3,
       "the maximum depth must be a whole number from 1 to 1000000, found 1.5"},
      {"tropism: 0 0 0, 1\naxiom: F", 1, 10, 1, "the tropism vector must not be zero"},
      {"maximum depth: 2\naxiom: F", 1, 1, 0,
       "'maximum depth:' belongs in an 'interpretation:' or 'decomposition:' section"},
      {"interpretation:\nproductions:\nmaximum depth: 2\naxiom: F", 3, 1, 0,
       "'maximum depth:' belongs in an 'interpretation:' or 'decomposition:' section"},
  });
}

TEST_CASE("diagnostics: duplicate statements") {
  check_all({
      {"lsystem: a\nlsystem: b\naxiom: F", 2, 1, 0, "duplicate 'lsystem:' (first at line 1)"},
      {"derivation length: 1\n\nderivation length: 2\naxiom: F", 3, 1, 0,
       "duplicate 'derivation length:' (first at line 1)"},
      {"seed: 1\nseed: 2\naxiom: F", 2, 1, 0, "duplicate 'seed:' (first at line 1)"},
      {"angle: 1\naxiom: F\nangle: 2", 3, 1, 0, "duplicate 'angle:' (first at line 1)"},
      {"tropism: 0 0 1, 1\ntropism: 0 0 1, 1\naxiom: F", 2, 1, 0,
       "duplicate 'tropism:' (first at line 1)"},
      {"axiom: F\naxiom: G", 2, 1, 0, "duplicate 'axiom:' (first at line 1)"},
      // One maximum depth per section.
      {"interpretation:\nmaximum depth: 2\nmaximum depth: 3\naxiom: F", 3, 1, 0,
       "duplicate 'maximum depth:' in the interpretation section (first at line 2)"},
      {"decomposition:\nmaximum depth: 2\ninterpretation:\nmaximum depth: 2\n"
       "decomposition:\nmaximum depth: 3\naxiom: F",
       6, 1, 0, "duplicate 'maximum depth:' in the decomposition section (first at line 2)"},
      // The span of a duplicate define is its name.
      {"define a = 1\ndefine a = 2\naxiom: F", 2, 8, 1,
       "duplicate define 'a' (first defined at line 1)"},
      {"define ab = 1\ndefine T = [1]\ndefine  ab = [2]\naxiom: F", 3, 9, 2,
       "duplicate define 'ab' (first defined at line 1)"},
  });
}

TEST_CASE("diagnostics: built-in names, ignore with consider") {
  check_all({
      {"define sin = 1\naxiom: F", 1, 8, 3, "'sin' is a built-in name and cannot be defined"},
      {"define pi = 1\naxiom: F", 1, 8, 2, "'pi' is a built-in name and cannot be defined"},
      {"define rand = 1\naxiom: F", 1, 8, 4, "'rand' is a built-in name and cannot be defined"},
      {"define clamp = [1]\naxiom: F", 1, 8, 5, "'clamp' is a built-in name and cannot be defined"},
      {"ignore: F\nconsider: G\naxiom: F", 2, 1, 0,
       "'consider:' cannot be used with 'ignore:' (line 1): a file has at most one of the two"},
      {"axiom: F\nconsider: G\n\nignore: +", 4, 1, 0,
       "'ignore:' cannot be used with 'consider:' (line 2): a file has at most one of the two"},
      {"ignore: F\nignore: G\naxiom: F", 2, 1, 0, "duplicate 'ignore:' (first at line 1)"},
      {"consider: F\nconsider: G\naxiom: F", 2, 1, 0, "duplicate 'consider:' (first at line 1)"},
  });
}

TEST_CASE("diagnostics: a file without an axiom") {
  check_all({
      {"define a = 1", 1, 1, 0, "the file has no 'axiom:'"},
      {"", 1, 1, 0, "the file has no 'axiom:'"},
      {"# only a comment\n", 1, 1, 0, "the file has no 'axiom:'"},
      {"\n\nA --> B\n", 1, 1, 0, "the file has no 'axiom:'"},
  });
}

// ---------------------------------------------------------------------------------------
// Modules: declarations, arity, brackets, predecessors.
TEST_CASE("diagnostics: module declarations and arity") {
  check_all({
      {"module F\naxiom: F", 1, 8, 1, "'F' is a turtle module and cannot be declared"},
      {"module Ab, @O(d)\naxiom: F", 1, 12, 2, "'@O' is a turtle module and cannot be declared"},
      {"module Ab, Ab\naxiom: F", 1, 12, 2, "module 'Ab' is declared twice (first at line 1)"},
      {"module Ab(x)\nmodule Cd, Ab\naxiom: F", 2, 12, 2,
       "module 'Ab' is declared twice (first at line 1)"},
      {"axiom: F[(1)]", 1, 9, 1, "'[' takes no parameters, found 1"},
      {"axiom: F\nA --> %(1, 2)", 2, 7, 1, "'%' takes no parameters, found 2"},
      // Query modules take three parameters, wherever they are written.
      {"axiom: F ?P(1, 2)", 1, 10, 2, "query module '?P' takes 3 parameters (x, y, z), found 2"},
      {"axiom: F\nA --> B ?H", 2, 9, 2, "query module '?H' takes 3 parameters (x, y, z), found 0"},
      {"axiom: A\nA > ?L(x, y, z, w) --> B", 2, 5, 2,
       "query module '?L' takes 3 parameters (x, y, z), found 4"},
      {"axiom: A\n?U(x) --> B", 2, 1, 2, "query module '?U' takes 3 parameters (x, y, z), found 1"},
      {"module ?P(x, y, z)\naxiom: F", 1, 8, 1, "expected a module name, found '?'"},
      // Arity mismatches: against a declaration, against the first use (singular, plural).
      {"module Apex(l)\naxiom: Apex", 2, 8, 4,
       "module 'Apex' has 1 parameter (declared at line 1), found 0"},
      {"axiom: A(1, 2) A", 1, 16, 1, "module 'A' has 2 parameters (first used at line 1), found 0"},
      {"axiom: B\nA --> B(1)", 2, 7, 1,
       "module 'B' has 0 parameters (first used at line 1), found 1"},
      {"axiom: A(1)\nA(x, y) --> B", 2, 1, 1,
       "module 'A' has 1 parameter (first used at line 1), found 2"},
      {"axiom: A(1)\nB < A(x) > C(y) --> D\nE --> C", 3, 7, 1,
       "module 'C' has 1 parameter (first used at line 2), found 0"},
  });
}

TEST_CASE("diagnostics: unbalanced brackets in the axiom and in successors") {
  check_all({
      {"axiom: F]", 1, 9, 1, "']' without a matching '['"},
      {"axiom: F[F]]F", 1, 12, 1, "']' without a matching '['"},
      // The position of a missing ']' is just after the last module.
      {"axiom: F[+F", 1, 12, 0, "expected ']' to close '[' at line 1, column 9"},
      {"axiom: [", 1, 9, 0, "expected ']' to close '[' at line 1, column 8"},
      {"axiom: F\nA --> F]", 2, 8, 1, "']' without a matching '['"},
      {"axiom: F\nB --> [F", 2, 9, 0, "expected ']' to close '[' at line 2, column 7"},
      {"axiom: F\nB --> F[[F]F", 2, 13, 0, "expected ']' to close '[' at line 2, column 8"},
  });
  // Two '[' left open: two errors, one per '['.
  Compilation c = lsys::compile_source("test.lsys", "axiom: [F[F");
  REQUIRE(c.diagnostics.all().size() == 2);
  CHECK(c.diagnostics.all()[0].message == "expected ']' to close '[' at line 1, column 8");
  CHECK(c.diagnostics.all()[1].message == "expected ']' to close '[' at line 1, column 10");
  // A bracket open across lines is a continuation; closed there, all is well.
  CHECK(lsys::compile_source("test.lsys", "axiom: F[\n+F]\n").program.has_value());
}

TEST_CASE("diagnostics: left contexts and predecessors") {
  check_all({
      {"axiom: F\n] < A --> B", 2, 1, 1, "a left context cannot contain ']'"},
      {"axiom: F\nA[ < B --> C", 2, 2, 1, "a left context cannot contain '['"},
      {"axiom: F\n[ --> F", 2, 1, 1, "'[' cannot be rewritten"},
      {"axiom: F\n] --> F", 2, 1, 1, "']' cannot be rewritten"},
  });
  // '[' and ']' are allowed in a right context.
  CHECK(lsys::compile_source("test.lsys", "axiom: A[B]C\nA > [B]C --> D").program.has_value());
}

TEST_CASE("diagnostics: a parameter of the axiom that is not finite") {
  check_all({
      {"axiom: A(1e400)", 1, 10, 5, "the axiom's parameter is not finite (inf)"},
      {"axiom: F A(-exp(1000))", 1, 12, 1, "the axiom's parameter is not finite (-inf)"},
  });
}

TEST_CASE("diagnostics: an empty axiom is a warning") {
  check_only({"axiom:", 1, 1, 0, "the axiom is empty", Severity::Warning});
  check_only(
      {"lsystem: x\naxiom:   # nothing yet", 2, 1, 0, "the axiom is empty", Severity::Warning});
}

// ---------------------------------------------------------------------------------------
// Names: formals, defines, tables and functions.
TEST_CASE("diagnostics: unknown names, tables and functions") {
  check_all({
      // In a production: formals and defines are known.
      {"axiom: A(1)\nA(x) --> B(y)", 2, 12, 1, "unknown name 'y'"},
      {"axiom: A(1)\nA(x) : z > 0 --> B", 2, 8, 1, "unknown name 'z'"},
      {"axiom: A(1)\nA(x) --> B(x) : p", 2, 17, 1, "unknown name 'p'"},
      {"define T = [1, 2]\naxiom: A(1)\nA(x) --> B(T)", 3, 12, 1,
       "'T' is a table: index it as T[i]"},
      {"axiom: A(1)\nA(x) --> B(U[x])", 2, 12, 1, "unknown table 'U'"},
      {"axiom: A(1)\nA(x) --> B(foo(x))", 2, 12, 3, "unknown function 'foo'"},
      // In constants (defines, the axiom, statement values): the message says where.
      {"axiom: F(y)", 1, 10, 1, "unknown name 'y' in the axiom"},
      {"define a = b\naxiom: F", 1, 12, 1, "unknown name 'b' in a define"},
      {"define T = [1, b]\naxiom: F", 1, 16, 1, "unknown name 'b' in a define"},
      {"angle: z\naxiom: F", 1, 8, 1, "unknown name 'z' in the angle"},
      {"derivation length: n\naxiom: F", 1, 20, 1, "unknown name 'n' in the derivation length"},
      {"seed: s\naxiom: F", 1, 7, 1, "unknown name 's' in the seed"},
      {"tropism: 0 0 q, 1\naxiom: F", 1, 14, 1, "unknown name 'q' in tropism"},
      {"interpretation:\nmaximum depth: m\naxiom: F", 2, 16, 1,
       "unknown name 'm' in the maximum depth"},
      {"define T = [1, 2]\naxiom: F(T)", 2, 10, 1, "'T' is a table: index it as T[i]"},
      {"axiom: F(U[0])", 1, 10, 1, "unknown table 'U'"},
      {"axiom: F(foo(1))", 1, 10, 3, "unknown function 'foo'"},
      // A define is known only after it.
      {"define a = b\ndefine b = 1\naxiom: F", 1, 12, 1, "unknown name 'b' in a define"},
  });
}

TEST_CASE("diagnostics: wrong number of function arguments") {
  check_all({
      {"axiom: A(1)\nA(x) --> B(min(x))", 2, 12, 3, "'min' takes 2 arguments, found 1"},
      {"axiom: A(1)\nA(x) --> B(rand(x))", 2, 12, 4, "'rand' takes 2 arguments, found 1"},
      {"axiom: A(1)\nA(x) --> B(nrand(x, 1, 2))", 2, 12, 5, "'nrand' takes 2 arguments, found 3"},
      {"axiom: A(1)\nA(x) : clamp(x, 1) --> B", 2, 8, 5, "'clamp' takes 3 arguments, found 2"},
      {"axiom: F(sqrt(1, 2))", 1, 10, 4, "'sqrt' takes 1 argument, found 2"},
      {"define a = atan2(1)\naxiom: F", 1, 12, 5, "'atan2' takes 2 arguments, found 1"},
      {"axiom: F(sin())", 1, 10, 3, "'sin' takes 1 argument, found 0"},
  });
}

TEST_CASE("diagnostics: formals, table ranges, random draws, probabilities") {
  check_all({
      {"axiom: A(1, 2)\nA(x, x) --> B", 2, 6, 1, "duplicate parameter 'x'"},
      {"axiom: A(1)B(2)\nA(x) < B(x) --> C", 2, 10, 1, "duplicate parameter 'x'"},
      {"axiom: A(1)B(2)\nA(x) > B(x) --> C", 2, 10, 1, "duplicate parameter 'x'"},
      {"define T = [1, 2]\naxiom: F(T[2])", 2, 12, 1,
       "index 2 is out of range of table 'T' (2 entries)"},
      {"define T = [1, 2]\naxiom: F(T[-1])", 2, 12, 1,
       "index -1 is out of range of table 'T' (2 entries)"},
      {"define T = [7]\ndefine U = [T[1]]\naxiom: F", 2, 15, 1,
       "index 1 is out of range of table 'T' (1 entry)"},
      // A constant index in a production is checked when the production is lowered.
      {"define T = [1, 2]\naxiom: A\nA --> B(T[5])", 3, 11, 1,
       "index 5 is out of range of table 'T' (2 entries)"},
      {"define T = [1, 2]\naxiom: A\nA : T[2] > 0 --> B", 3, 7, 1,
       "index 2 is out of range of table 'T' (2 entries)"},
      {"axiom: F(rand(0, 1))", 1, 10, 4,
       "'rand' cannot be used in the axiom: random draws belong in productions"},
      {"define a = nrand(0, 1)\naxiom: F", 1, 12, 5,
       "'nrand' cannot be used in a define: random draws belong in productions"},
      // The two probabilities sum to 1, so the negative one is the only diagnostic.
      {"axiom: A\nA --> B : -0.5\nA --> C : 1.5", 2, 11, 1, "negative probability -0.5"},
  });
}

TEST_CASE("diagnostics: probabilities that do not sum to 1 are a warning") {
  check_only({"axiom: A\nA --> B : 0.5\nA --> C : 0.25", 2, 1, 1,
              "the probabilities of these productions sum to 0.75, not 1", Severity::Warning});
  // A group is one predecessor with the same contexts and condition, per rule set.
  check_only({"axiom: A\nA --> B : 0.5\nA --> C : 0.5\nB < A --> C : 0.5", 4, 5, 1,
              "the probabilities of these productions sum to 0.5, not 1", Severity::Warning});
  check_only({"axiom: A\ninterpretation:\nA --> B : 2", 3, 1, 1,
              "the probabilities of these productions sum to 2, not 1", Severity::Warning});
  // Probabilities over formals are not checked; sums of 1 are silent.
  for (const char* ok : {"axiom: A(1)\nA(x) --> B : x\nA(x) --> C : 0.2",
                         "define p = 0.25\naxiom: A\nA --> B : p\nA --> C : 1 - p",
                         "axiom: A\nA --> B : 0.3\nA --> C : 0.3\nA --> D : 0.4"}) {
    INFO(ok);
    Compilation c = lsys::compile_source("test.lsys", ok);
    CHECK(c.diagnostics.all().empty());
    CHECK(c.program.has_value());
  }
}

// ---------------------------------------------------------------------------------------
