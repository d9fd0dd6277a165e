// The syntactic layer of the front end: each logical statement of a file through PEGTL, into a
// parse tree or a syntax error that names the token found; and what the compiler reads off the
// parse trees before it builds the AST (declared modules, includes, failed defines).
#include "lsys/compiler/parse.hpp"

#include <algorithm>
#include <cctype>
#include <string_view>

#include <fmt/format.h>
#include <tao/pegtl/contrib/limit_depth.hpp>

#include "front.hpp"
#include "lsys/grammar/errors.hpp"
#include "lsys/grammar/grammar.hpp"

namespace lsys {

namespace g = grammar;
namespace pegtl = tao::pegtl;

template <typename Rule>
using selector = pt::selector<
    Rule,
    pt::store_content::on<
        g::number, g::name, g::variable, g::call, g::table_index, g::op_pow, g::op_neg, g::op_not,
        g::op_mul, g::op_add, g::op_rel, g::op_eq, g::op_and, g::op_or, g::module, g::symbol,
        g::module_sequence, g::successor, g::pattern_module, g::formal, g::no_context, g::pattern,
        g::lhs_left, g::lhs_right, g::condition, g::probability, g::production, g::table,
        g::symbol_list, g::declared_module, g::module_name, g::string_body, g::section_name,
        g::lsystem_name, g::tropism_value, g::lsystem_statement, g::define_statement,
        g::derivation_length_statement, g::axiom_statement, g::seed_statement, g::angle_statement,
        g::ignore_statement, g::consider_statement, g::module_statement, g::include_statement,
        g::section_statement, g::maximum_depth_statement, g::end_statement, g::tropism_statement>,
    pt::fold_one::on<g::power, g::unary, g::product, g::sum, g::relation, g::equality,
                     g::conjunction, g::disjunction, g::expr,
                     // The rules of errors.hpp that hold selected nodes: PEGTL's parse tree
                     // calls the control's failure() (which raises their message) only for
                     // selected rules and for leaves, so they are selected here and folded
                     // away (each has exactly one child).
                     g::expr_required, g::unary_required, g::product_required, g::sum_required,
                     g::relation_required, g::equality_required, g::conjunction_required,
                     g::formal_required, g::pattern_required, g::name_required,
                     g::define_value_required, g::symbol_list_required, g::declared_module_required,
                     g::string_required, g::tropism_value_required, g::statement>>;

namespace {

bool is_ident(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

// The token at a position of a statement's text, for "found 'x'" in messages.
std::string token_at(std::string_view text, std::size_t offset) {
  while (offset < text.size() && (text[offset] == ' ' || text[offset] == '\t')) ++offset;
  if (offset >= text.size() || text[offset] == '\n') return {};
  for (std::string_view arrow : {"-->", "->"})
    if (text.substr(offset, arrow.size()) == arrow) return std::string(arrow);
  std::size_t end = offset + 1;
  if (is_ident(text[offset]) || text[offset] == '.')
    while (end < text.size() && (is_ident(text[end]) || text[end] == '.')) ++end;
  return std::string(text.substr(offset, end - offset));
}

// The line (0-based, within the statement) and column of the last '(' not closed before
// `end`.
std::optional<std::pair<std::uint32_t, std::uint32_t>> unclosed_paren(std::string_view text,
                                                                      std::size_t end) {
  std::vector<std::size_t> open;
  for (std::size_t i = 0; i < end && i < text.size(); ++i) {
    if (text[i] == '(') open.push_back(i);
    if (text[i] == ')' && !open.empty()) open.pop_back();
  }
  if (open.empty()) return std::nullopt;
  std::size_t at = open.back();
  std::size_t line_start = text.rfind('\n', at);
  std::uint32_t line = 0;
  for (std::size_t i = 0; i < at; ++i) line += text[i] == '\n';
  std::size_t column = line_start == std::string_view::npos ? at + 1 : at - line_start;
  return std::make_pair(line, static_cast<std::uint32_t>(column));
}

// Bounds the recursion of the parser (rule nesting).
constexpr std::size_t kMaxRuleDepth = 2000;
template <typename Rule>
struct depth_limit : pegtl::limit_depth<kMaxRuleDepth> {};

// The start of a `define` statement, up to its name: "define" and a space.
struct define_start : pegtl::seq<pegtl::star<pegtl::blank>, g::kw_define, pegtl::one<' '>,
                                 pegtl::star<pegtl::blank>> {};

// The name a `define` statement defines, if the text starts like one.
std::optional<std::string> defined_name(std::string_view text) {
  pegtl::memory_input in(text.data(), text.size(), "");
  if (!pegtl::parse<define_start>(in)) return std::nullopt;
  const char* begin = in.current();
  if (!pegtl::parse<g::name>(in)) return std::nullopt;
  return std::string(begin, in.current());
}

// The message of a rule's failure, told by the rule that failed: what was found instead, or
// where the '(' opened that a missing ')' would close. `at` is the failing byte.
std::string syntax_message(const g::syntax_error& e, const LogicalStatement& st, std::size_t at,
                           const std::string& found) {
  if (e.failed_at<g::end_of_statement>()) return fmt::format("unexpected '{}'", found);
  std::string message(e.message());
  if (e.failed_at<g::close_paren>() && found.empty())
    if (auto open = unclosed_paren(st.text, at))
      message += fmt::format(" to close '(' at line {}, column {}", st.first_line + open->first,
                             open->second);
  return message +
         (found.empty() ? ", found the end of the statement" : fmt::format(", found '{}'", found));
}

// Parses one logical statement into its tree, or reports its syntax error.
void parse_statement(LogicalStatement& st, ParsedFile& parsed, Diagnostics& diagnostics) {
  pegtl::memory_input<pegtl::tracking_mode::eager, pegtl::eol::lf_crlf, std::string_view> in(
      st.text.data(), st.text.data() + st.text.size(), parsed.source_name, 0, st.first_line, 1);
  auto report = [&](const pegtl::position& pos, const std::string& message, std::size_t length) {
    if (std::optional<std::string> name = defined_name(st.text))
      parsed.failed_defines.insert(*name);
    diagnostics.error(
        Span{parsed.file, static_cast<std::uint32_t>(pos.line),
             static_cast<std::uint32_t>(pos.column), static_cast<std::uint32_t>(length)},
        message);
  };
  try {
    st.tree = pt::parse<g::statement_line, selector, depth_limit, g::control>(in);
  } catch (const g::syntax_error& e) {
    const pegtl::position& pos = e.positions().front();
    const std::string found = token_at(st.text, pos.byte);
    report(pos, syntax_message(e, st, pos.byte, found), found.size());
  } catch (const pegtl::parse_error& e) {
    // The grammar's rules raise syntax_error: a plain parse_error is the depth limit's.
    report(e.positions().front(), "nested too deeply", 0);
  }
}

}  // namespace

Parser::Parser(SourceSet& sources, Diagnostics& diagnostics)
    : sources_(sources), diagnostics_(diagnostics) {}
Parser::~Parser() = default;

std::size_t Parser::parse(std::uint32_t file) {
  auto parsed = std::make_unique<ParsedFile>();
  parsed->file = file;
  parsed->source_name = sources_.file(file).path;
  const SourceFile& source = sources_.file(file);
  // A NUL byte is never in a text file: one error, and nothing else is read.
  if (std::size_t nul = source.text.find('\0'); nul != std::string::npos) {
    const auto& starts = source.line_starts;
    const auto line = static_cast<std::size_t>(std::upper_bound(starts.begin(), starts.end(), nul) -
                                               starts.begin());
    diagnostics_.error(Span{file, static_cast<std::uint32_t>(line),
                            static_cast<std::uint32_t>(nul - starts[line - 1] + 1), 1},
                       "a NUL byte: this is a binary file, not .lsys text");
    files_.push_back(std::move(parsed));
    return files_.size() - 1;
  }
  split_statements(source.text, *parsed);

  for (LogicalStatement& st : parsed->statements) parse_statement(st, *parsed, diagnostics_);
  files_.push_back(std::move(parsed));
  return files_.size() - 1;
}

DeclaredNames Parser::declared(std::size_t parsed) const {
  DeclaredNames names;
  for (const LogicalStatement& st : files_.at(parsed)->statements) {
    if (!st.tree || st.tree->children.empty()) continue;
    const pt::node& n = *st.tree->children.front();
    if (!n.is_type<g::module_statement>()) continue;
    for (const auto& m : n.children) names.insert(m->children[0]->string());
  }
  return names;
}

DeclaredNames Parser::failed_defines(std::size_t parsed) const {
  return files_.at(parsed)->failed_defines;
}

std::vector<std::pair<std::string, Span>> Parser::includes(std::size_t parsed) const {
  std::vector<std::pair<std::string, Span>> out;
  const ParsedFile& pf = *files_.at(parsed);
  for (const LogicalStatement& st : pf.statements) {
    if (!st.tree || st.tree->children.empty()) continue;
    const pt::node& n = *st.tree->children.front();
    if (!n.is_type<g::include_statement>()) continue;
    const pt::node& path = *n.children.front();
    auto b = path.begin();
    out.emplace_back(path.string(), Span{pf.file, static_cast<std::uint32_t>(b.line),
                                         static_cast<std::uint32_t>(b.column),
                                         static_cast<std::uint32_t>(path.string().size())});
  }
  return out;
}

}  // namespace lsys
