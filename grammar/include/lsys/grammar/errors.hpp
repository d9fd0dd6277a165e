// The error-message table: every rule of grammar.hpp whose failure is a user error, with the
// message reported at the failing position. A rule listed here raises a syntax_error whenever
// it fails (the control below), so only rules at points of no return are listed.
#pragma once

#include <typeinfo>

#include "lsys/grammar/grammar.hpp"

namespace lsys::grammar {

template <typename Rule>
inline constexpr const char* error_message = nullptr;

// clang-format off
template <> inline constexpr auto error_message<expr_required> = "expected an expression";
template <> inline constexpr auto error_message<close_paren> = "expected ')'";
template <> inline constexpr auto error_message<close_table_index> = "expected ']' after the table index";
template <> inline constexpr auto error_message<ternary_colon> = "expected ':' in the conditional expression";
template <> inline constexpr auto error_message<unary_required> = "expected an operand";
template <> inline constexpr auto error_message<product_required> = "expected an operand after the operator";
template <> inline constexpr auto error_message<sum_required> = "expected an operand after the comparison";
template <> inline constexpr auto error_message<relation_required> = "expected an operand after the equality operator";
template <> inline constexpr auto error_message<equality_required> = "expected an operand after '&&'";
template <> inline constexpr auto error_message<conjunction_required> = "expected an operand after '||'";
template <> inline constexpr auto error_message<query_letter> = "expected P, H, L or U after '?' (a query module)";
template <> inline constexpr auto error_message<formal_required> = "expected a parameter name";
template <> inline constexpr auto error_message<pattern_required> = "expected a module";
template <> inline constexpr auto error_message<arrow_required> = "expected '-->'";
template <> inline constexpr auto error_message<statement_colon> = "expected ':'";
template <> inline constexpr auto error_message<name_required> = "expected a name";
template <> inline constexpr auto error_message<lsystem_name> = "expected a name or a number";
template <> inline constexpr auto error_message<equals> = "expected '='";
template <> inline constexpr auto error_message<table_close> = "expected ']' to close the table";
template <> inline constexpr auto error_message<define_value_required> = "expected a value or a table";
template <> inline constexpr auto error_message<symbol_list_required> = "expected module names";
template <> inline constexpr auto error_message<declared_module_required> = "expected a module name";
template <> inline constexpr auto error_message<string_close> = "expected '\"' to close the string";
template <> inline constexpr auto error_message<string_required> = "expected a quoted file name";
template <> inline constexpr auto error_message<tropism_value_required> = "expected a number";
template <> inline constexpr auto error_message<tropism_separator> = "expected 'tropism: X Y Z, E'";
template <> inline constexpr auto error_message<tropism_comma> = "expected ',' before the tropism strength";
template <> inline constexpr auto error_message<statement> = "expected a statement or a production";
template <> inline constexpr auto error_message<end_of_statement> = "unexpected text after the statement";
// clang-format on

// The failure of a rule of the table: its message, at the failing position, and which rule it
// was, so that the compiler adds to a message by rule (never by its text).
struct syntax_error : pegtl::parse_error {
  template <typename ParseInput>
  syntax_error(const char* message, const ParseInput& in, const std::type_info& rule)
      : pegtl::parse_error(message, in), rule_(&rule) {}

  template <typename Rule>
  bool failed_at() const {
    return *rule_ == typeid(Rule);
  }

 private:
  const std::type_info* rule_;
};

// PEGTL's control for the grammar: a rule with a message raises a syntax_error where it
// fails (as pegtl::must_if does with its parse_error); every other rule fails quietly.
template <typename Rule>
struct control : pegtl::normal<Rule> {
  template <typename ParseInput, typename... States>
  static void failure(const ParseInput& in, States&&... st) {
    if constexpr (error_message<Rule> != nullptr)
      raise(in, st...);
    else
      pegtl::normal<Rule>::failure(in, st...);
  }

  template <typename ParseInput, typename... States>
  [[noreturn]] static void raise(const ParseInput& in, States&&...) {
    static_assert(error_message<Rule> != nullptr, "a rule that raises needs a message");
    throw syntax_error(error_message<Rule>, in, typeid(Rule));
  }
};

}  // namespace lsys::grammar
