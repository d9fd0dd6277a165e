// The .lsys grammar (../shared/LANGUAGE.md) as PEGTL rules: one empty struct per rule, no
// actions, no evaluation. The unit of parsing is one logical statement: the compiler's
// lexical layer splits a file into statements (joining lines while a '(' or '[' is open)
// and blanks out comments, so whitespace inside a statement may include line breaks.
// Every rule whose failure is a user error carries a message in errors.hpp.
#pragma once

#include <tao/pegtl.hpp>

namespace lsys::grammar {

namespace pegtl = tao::pegtl;
using namespace pegtl;  // NOLINT: rule vocabulary

// ws <- (' ' | '\t' | '\r' | '\n')*
struct ws : star<space> {};
struct comma : seq<ws, one<','>, ws> {};

// name <- letter (letter | digit | '_')*
struct name : seq<alpha, star<identifier_other>> {};

// number <- (digit+ ('.' digit*)? | '.' digit+) (('e' | 'E') ('+' | '-')? digit+)?
struct exponent : seq<one<'e', 'E'>, opt<one<'+', '-'>>, plus<digit>> {};
struct number : seq<sor<seq<plus<digit>, opt<one<'.'>, star<digit>>>, seq<one<'.'>, plus<digit>>>,
                    opt<exponent>> {};

// ---------------------------------------------------------------------------------------
// Expressions, lowest precedence first:
//   ?:  ||  &&  == !=  < <= > >=  + -  * / %  unary - !  ^ (right associative)
struct expr;
struct expr_required : seq<expr> {};
struct close_paren : one<')'> {};
struct close_table_index : one<']'> {};
struct ternary_colon : one<':'> {};

struct arguments : opt<expr, star<comma, expr_required>> {};
struct call : seq<name, ws, one<'('>, ws, arguments, ws, close_paren> {};
struct table_index : seq<name, ws, one<'['>, ws, expr_required, ws, close_table_index> {};
struct variable : name {};
struct paren : seq<one<'('>, ws, expr_required, ws, close_paren> {};
struct primary : sor<number, paren, call, table_index, variable> {};

struct unary;
struct unary_required : seq<unary> {};
struct op_pow : one<'^'> {};
struct power : seq<primary, opt<ws, op_pow, ws, unary_required>> {};
struct op_neg : seq<one<'-'>, not_at<sor<one<'>'>, string<'-', '>'>>>> {};
struct op_not : seq<one<'!'>, not_at<one<'='>>> {};
struct unary : sor<seq<sor<op_neg, op_not>, ws, unary_required>, power> {};

struct op_mul : one<'*', '/', '%'> {};
struct product : seq<unary, star<ws, op_mul, ws, unary_required>> {};
struct product_required : seq<product> {};
// '-' is not an operator where it starts an arrow ("-->", "->").
struct op_add : sor<one<'+'>, seq<one<'-'>, not_at<sor<one<'>'>, string<'-', '>'>>>>> {};
struct sum : seq<product, star<ws, op_add, ws, product_required>> {};
struct sum_required : seq<sum> {};
struct op_rel : sor<string<'<', '='>, string<'>', '='>, one<'<'>, one<'>'>> {};
struct relation : seq<sum, star<ws, op_rel, ws, sum_required>> {};
struct relation_required : seq<relation> {};
struct op_eq : sor<string<'=', '='>, string<'!', '='>> {};
struct equality : seq<relation, star<ws, op_eq, ws, relation_required>> {};
struct equality_required : seq<equality> {};
struct op_and : string<'&', '&'> {};
struct conjunction : seq<equality, star<ws, op_and, ws, equality_required>> {};
struct conjunction_required : seq<conjunction> {};
struct op_or : string<'|', '|'> {};
struct disjunction : seq<conjunction, star<ws, op_or, ws, conjunction_required>> {};
struct conditional
    : seq<disjunction, opt<ws, one<'?'>, ws, expr_required, ws, ternary_colon, ws, expr_required>> {
};
struct expr : conditional {};

// ---------------------------------------------------------------------------------------
// Modules. A name run ("FF", "Apex") is split into modules by the compiler, which knows the
// declared multi-letter names; '@' followed by letters is one module.
struct arrow : sor<string<'-', '-', '>'>, string<'-', '>'>, utf8::one<U'\u2192'>> {};
// The one-character turtle symbols that are not letters: those of the turtle alphabet
// (lsys/ir/turtle_alphabet.hpp), spelled here because grammar/ includes nothing of ours;
// tests/grammar/tables_test.cpp fails if the two differ.
struct turtle_symbol : one<'+', '-', '&', '^', '\\', '/', '|', '$', '[', ']', '!', ';', '\'', '{',
                           '}', '.', '~', '%'> {};
struct at_name : seq<one<'@'>, plus<alpha>> {};
// query_name <- '?' ('P' | 'H' | 'L' | 'U')       (the query modules ?P ?H ?L ?U)
// A '?' never ends a module sequence or a pattern, so one not followed by a query letter is
// an error there.
struct query_letter : one<'P', 'H', 'L', 'U'> {};
struct query_name : seq<one<'?'>, query_letter> {};
struct module_name : sor<at_name, name> {};
// quoted_name <- '`' (!('`' | blank) .)+ '`'      (any other module name, as cpfg's
// one-character modules `#`, `,`, `_`: the name between the backquotes)
struct quoted_name : seq<one<'`'>, plus<not_one<'`', ' ', '\t', '\n', '\r'>>, one<'`'>> {};
struct symbol : sor<seq<not_at<arrow>, turtle_symbol>, query_name, quoted_name, module_name> {};

// module <- symbol ('(' (expr (',' expr)*)? ')')?      (no space before '(')
struct module_arguments : seq<one<'('>, ws, arguments, ws, close_paren> {};
struct module : seq<symbol, opt<module_arguments>> {};
struct module_sequence : star<ws, module> {};

// pattern module <- symbol ('(' (name (',' name)*)? ')')?     (formal parameters)
struct formal : name {};
struct formal_required : seq<formal> {};
struct formals : seq<one<'('>, ws, opt<formal, star<comma, formal_required>>, ws, close_paren> {};
struct pattern_module : seq<symbol, opt<formals>> {};
struct no_context : one<'*'> {};
struct pattern : sor<no_context, plus<ws, pattern_module>> {};
struct pattern_required : seq<pattern> {};

// production <- (LEFT '<')? PRED ('>' RIGHT)? (':' CONDITION)? ARROW SUCCESSOR (':' PROB)?
struct left_marker : one<'<'> {};
struct right_marker : one<'>'> {};
struct lhs_left : seq<ws, left_marker, ws, pattern_required> {};
struct lhs_right : seq<ws, right_marker, ws, pattern_required> {};
struct no_condition : one<'*'> {};  // cpfg: ': *' is no condition
struct condition : seq<ws, one<':'>, ws, sor<no_condition, expr_required>> {};
struct arrow_required : seq<arrow> {};
struct successor : module_sequence {};
struct probability : seq<ws, one<':'>, ws, expr_required> {};
struct production : seq<pattern, opt<lhs_left>, opt<lhs_right>, opt<condition>, ws, arrow_required,
                        successor, opt<probability>> {};

// ---------------------------------------------------------------------------------------
// Statements. Their keywords, once: the statements below are spelled with them, and the
// compiler's lexical layer asks statement_keyword whether a line starts a statement of its own
// (then it never continues the statement above).
template <typename Key>
struct keyword : seq<Key, not_at<identifier_other>> {};
struct kw_lsystem : sor<TAO_PEGTL_STRING("lsystem"), TAO_PEGTL_STRING("Lsystem")> {};
struct kw_define : TAO_PEGTL_STRING("define") {};
struct kw_derivation : TAO_PEGTL_STRING("derivation") {};
struct kw_axiom : sor<TAO_PEGTL_STRING("axiom"), TAO_PEGTL_STRING("Axiom")> {};
struct kw_seed : TAO_PEGTL_STRING("seed") {};
struct kw_angle : TAO_PEGTL_STRING("angle") {};
struct kw_ignore : TAO_PEGTL_STRING("ignore") {};
struct kw_consider : TAO_PEGTL_STRING("consider") {};
struct kw_module : TAO_PEGTL_STRING("module") {};
struct kw_include : TAO_PEGTL_STRING("include") {};
// "homomorphism" is cpfg's word for interpretation.
struct section_name : sor<TAO_PEGTL_STRING("productions"), TAO_PEGTL_STRING("interpretation"),
                          TAO_PEGTL_STRING("homomorphism"), TAO_PEGTL_STRING("decomposition")> {};
struct kw_maximum : TAO_PEGTL_STRING("maximum") {};
struct kw_endlsystem : TAO_PEGTL_STRING("endlsystem") {};
struct kw_tropism : TAO_PEGTL_STRING("tropism") {};
template <typename... Keys>
struct any_keyword : sor<keyword<Keys>...> {};
struct statement_keyword : any_keyword<kw_lsystem, kw_define, kw_derivation, kw_axiom, kw_seed,
                                       kw_angle, kw_ignore, kw_consider, kw_module, kw_include,
                                       section_name, kw_maximum, kw_endlsystem, kw_tropism> {};

struct colon : one<':'> {};
struct statement_colon : seq<ws, colon, ws> {};

struct name_required : seq<name> {};
// cpfg numbers its L-systems ("Lsystem: 1"), so a name may also be a number.
struct lsystem_name : plus<identifier_other> {};
struct lsystem_statement : seq<keyword<kw_lsystem>, statement_colon, lsystem_name> {};

struct equals : one<'='> {};
struct table_close : one<']'> {};
struct table : seq<one<'['>, ws, list<expr_required, comma>, ws, table_close> {};
struct define_value : sor<table, expr> {};
struct define_value_required : seq<define_value> {};
struct define_statement
    : seq<keyword<kw_define>, ws, name_required, ws, equals, ws, define_value_required> {};

struct derivation_length_statement
    : seq<keyword<kw_derivation>, plus<blank>, keyword<TAO_PEGTL_STRING("length")>, statement_colon,
          expr_required> {};
struct axiom_statement : seq<keyword<kw_axiom>, statement_colon, module_sequence> {};
struct seed_statement : seq<keyword<kw_seed>, statement_colon, expr_required> {};
struct angle_statement : seq<keyword<kw_angle>, statement_colon, expr_required> {};

struct symbol_list : plus<ws, symbol> {};
struct symbol_list_required : seq<symbol_list> {};
struct ignore_statement : seq<keyword<kw_ignore>, statement_colon, symbol_list_required> {};
struct consider_statement : seq<keyword<kw_consider>, statement_colon, symbol_list_required> {};

struct declared_module : seq<module_name, opt<formals>> {};
struct declared_module_required : seq<declared_module> {};
struct module_statement
    : seq<keyword<kw_module>, plus<blank>, list<declared_module_required, comma>> {};

struct string_close : one<'"'> {};
struct string_body : star<not_one<'"', '\n'>> {};
struct string_literal : seq<one<'"'>, string_body, string_close> {};
struct string_required : seq<string_literal> {};
struct include_statement : seq<keyword<kw_include>, ws, string_required> {};

struct section_statement : seq<keyword<section_name>, ws, colon> {};
struct maximum_depth_statement
    : seq<keyword<kw_maximum>, plus<blank>, keyword<TAO_PEGTL_STRING("depth")>, statement_colon,
          expr_required> {};
struct end_statement : keyword<kw_endlsystem> {};

// tropism: X Y Z, E      (commas between X, Y and Z are optional)
struct tropism_value : seq<opt<one<'-'>, ws>, sor<number, name>> {};
struct tropism_value_required : seq<tropism_value> {};
struct tropism_separator : sor<comma, plus<space>> {};
struct tropism_comma : seq<ws, one<','>, ws> {};
struct tropism_statement : seq<keyword<kw_tropism>, statement_colon, tropism_value_required,
                               tropism_separator, tropism_value_required, tropism_separator,
                               tropism_value_required, tropism_comma, tropism_value_required> {};

struct statement : sor<lsystem_statement, define_statement, derivation_length_statement,
                       axiom_statement, seed_statement, angle_statement, ignore_statement,
                       consider_statement, module_statement, include_statement, section_statement,
                       maximum_depth_statement, end_statement, tropism_statement, production> {};
struct end_of_statement : eof {};
// A whole logical statement, as handed over by the lexical layer.
struct statement_line : seq<ws, statement, ws, end_of_statement> {};

}  // namespace lsys::grammar
