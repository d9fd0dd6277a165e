// Lexical layer (statements, continuation lines, comments), PEGTL parsing of each statement,
// and the parse tree → AST conversion.
#include "lsys/compiler/parse.hpp"

#include <algorithm>
#include <cstdlib>
#include <string_view>

#include <fmt/format.h>
#include <tao/pegtl/contrib/limit_depth.hpp>
#include <tao/pegtl/contrib/parse_tree.hpp>

#include "lsys/grammar/errors.hpp"
#include "lsys/grammar/grammar.hpp"

namespace lsys {

namespace g = grammar;
namespace pegtl = tao::pegtl;
namespace pt = tao::pegtl::parse_tree;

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

// One statement as the lexical layer hands it to PEGTL: its lines with comments blanked out.
struct LogicalStatement {
  std::uint32_t first_line = 0;
  std::string text;
  std::vector<ast::Line> lines_before;
  std::string comment;
  std::unique_ptr<pt::node> tree;  // null when the statement did not parse
};

constexpr std::string_view kKeywords[] = {
    "lsystem",       "Lsystem", "define",      "derivation",     "axiom",
    "Axiom",         "seed",    "angle",       "ignore",         "consider",
    "module",        "include", "productions", "interpretation", "homomorphism",
    "decomposition", "maximum", "endlsystem",  "tropism"};

bool is_ident(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
}

// Blanks the comment of a line (outside string literals) and returns it.
std::string take_comment(std::string& line) {
  bool in_string = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '"') in_string = !in_string;
    if (line[i] == '#' && !in_string) {
      std::string comment = line.substr(i + 1);
      for (std::size_t k = i; k < line.size(); ++k) line[k] = ' ';
      // Trailing blanks go, carriage returns of an old line end among them, so that the
      // printer writes what it reads back.
      const std::size_t end = comment.find_last_not_of(" \t\r\v\f");
      comment.erase(end == std::string::npos ? 0 : end + 1);
      if (!comment.empty() && comment.front() == ' ') comment.erase(0, 1);
      return comment.empty() ? std::string(" ") : comment;
    }
  }
  return {};
}

bool blank(std::string_view s) {
  return s.find_first_not_of(" \t\r") == std::string_view::npos;
}

int depth_change(std::string_view s) {
  int d = 0;
  bool in_string = false;
  for (char c : s) {
    if (c == '"') in_string = !in_string;
    if (in_string) continue;
    if (c == '(' || c == '[') ++d;
    if (c == ')' || c == ']') --d;
  }
  return d;
}

// A line that starts a statement of its own is never a continuation line.
bool starts_statement(std::string_view s) {
  if (s.find("->") != std::string_view::npos || s.find("\u2192") != std::string_view::npos)
    return true;
  std::size_t b = s.find_first_not_of(" \t");
  if (b == std::string_view::npos) return false;
  s.remove_prefix(b);
  for (std::string_view k : kKeywords)
    if (s.substr(0, k.size()) == k && (s.size() == k.size() || !is_ident(s[k.size()]))) return true;
  return false;
}

std::vector<std::string> split_lines(const std::string& text) {
  std::vector<std::string> lines;
  std::size_t begin = 0;
  while (begin <= text.size()) {
    std::size_t end = text.find('\n', begin);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(begin, end - begin);
    if (!line.empty() && line.back() == '\r') line.back() = ' ';
    lines.push_back(std::move(line));
    if (end == text.size()) break;
    begin = end + 1;
  }
  if (!lines.empty() && lines.back().empty()) lines.pop_back();
  return lines;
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

// Bounds the recursion of the parser (rule nesting) and of every pass over an expression.
constexpr std::size_t kMaxRuleDepth = 2000;
constexpr std::size_t kMaxExprDepth = 1000;
template <typename Rule>
struct depth_limit : pegtl::limit_depth<kMaxRuleDepth> {};

// The name a `define` statement defines, if the text starts like one.
std::optional<std::string> defined_name(std::string_view text) {
  std::size_t b = text.find_first_not_of(" \t");
  if (b == std::string_view::npos || text.substr(b, 7) != "define ") return std::nullopt;
  std::size_t n = text.find_first_not_of(" \t", b + 7);
  if (n == std::string_view::npos || !std::isalpha(static_cast<unsigned char>(text[n])))
    return std::nullopt;
  std::size_t e = n;
  while (e < text.size() && is_ident(text[e])) ++e;
  return std::string(text.substr(n, e - n));
}

}  // namespace

struct ParsedFile {
  std::uint32_t file = 0;
  // The file name the parse trees' nodes refer to (a node keeps a view of its input's
  // source name, so the name must live as long as the trees, not as the input).
  std::string source_name;
  std::vector<LogicalStatement> statements;
  std::vector<ast::Line> trailing_lines;
  DeclaredNames failed_defines;  // names of define statements that did not parse
};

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
    const auto line = static_cast<std::size_t>(
        std::upper_bound(starts.begin(), starts.end(), nul) - starts.begin());
    diagnostics_.error(Span{file, static_cast<std::uint32_t>(line),
                            static_cast<std::uint32_t>(nul - starts[line - 1] + 1), 1},
                       "a NUL byte: this is a binary file, not .lsys text");
    files_.push_back(std::move(parsed));
    return files_.size() - 1;
  }
  std::vector<std::string> lines = split_lines(source.text);

  // Comments and blank lines since the last statement. Blank lines at the start of the
  // file and repeated blank lines are dropped.
  std::vector<ast::Line> pending;
  bool seen_anything = false;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    std::string line = lines[i];
    std::string comment = take_comment(line);
    if (blank(line)) {
      if (!comment.empty()) {
        pending.push_back(ast::Line{false, comment == " " ? "" : comment});
        seen_anything = true;
      } else if (seen_anything && (pending.empty() || !pending.back().blank)) {
        pending.push_back(ast::Line{true, {}});
      }
      continue;
    }
    seen_anything = true;
    LogicalStatement st;
    st.first_line = static_cast<std::uint32_t>(i + 1);
    st.lines_before = std::move(pending);
    pending.clear();
    st.comment = comment == " " ? "" : comment;
    st.text = line;
    int depth = depth_change(line);
    while (depth > 0 && i + 1 < lines.size()) {
      std::string next = lines[i + 1];
      std::string next_comment = take_comment(next);
      if (starts_statement(next)) break;
      ++i;
      if (!next_comment.empty())
        st.lines_before.push_back(ast::Line{false, next_comment == " " ? "" : next_comment});
      st.text += '\n';
      st.text += next;
      depth += depth_change(next);
    }
    parsed->statements.push_back(std::move(st));
  }
  while (!pending.empty() && pending.back().blank) pending.pop_back();
  parsed->trailing_lines = std::move(pending);

  for (LogicalStatement& st : parsed->statements) {
    pegtl::memory_input<pegtl::tracking_mode::eager, pegtl::eol::lf_crlf, std::string_view> in(
        st.text.data(), st.text.data() + st.text.size(), parsed->source_name, 0, st.first_line, 1);
    try {
      st.tree = pt::parse<g::statement_line, selector, depth_limit, g::control>(in);
    } catch (const pegtl::parse_error& e) {
      const auto& pos = e.positions().front();
      std::string message(e.message());
      std::string found = token_at(st.text, pos.byte);
      bool too_deep = message.find("nesting depth exceeded") != std::string::npos;
      if (too_deep) {
        message = "nested too deeply";
        found.clear();
      }
      if (message == "expected ')'" && found.empty())
        if (auto open = unclosed_paren(st.text, pos.byte))
          message += fmt::format(" to close '(' at line {}, column {}", st.first_line + open->first,
                                 open->second);
      if (std::optional<std::string> name = defined_name(st.text))
        parsed->failed_defines.insert(*name);
      if (message.rfind("unexpected text", 0) == 0)
        message = fmt::format("unexpected '{}'", found);
      else if (!too_deep)
        message +=
            found.empty() ? ", found the end of the statement" : fmt::format(", found '{}'", found);
      diagnostics_.error(
          Span{file, static_cast<std::uint32_t>(pos.line), static_cast<std::uint32_t>(pos.column),
               static_cast<std::uint32_t>(found.size())},
          message);
    }
  }
  files_.push_back(std::move(parsed));
  return files_.size() - 1;
}

NameRunSplit split_name_run(std::string_view run, const DeclaredNames& names) {
  NameRunSplit out;
  std::size_t i = 0;
  while (i < run.size()) {
    std::size_t best = 0;
    for (std::size_t len = run.size() - i; len > 1; --len)
      if (names.count(run.substr(i, len)) != 0) {
        best = len;
        break;
      }
    if (best == 0) {
      if (std::isalpha(static_cast<unsigned char>(run[i])) == 0) {
        out.bad = i;
        return out;
      }
      best = 1;
    }
    out.lengths.push_back(best);
    i += best;
  }
  return out;
}

namespace {

class Builder {
 public:
  Builder(std::uint32_t file, const DeclaredNames& names, Diagnostics& diagnostics)
      : file_(file), names_(names), diagnostics_(diagnostics) {}

  Span span(const pt::node& n) const {
    auto b = n.begin();
    std::uint32_t length = 1;
    if (n.has_content()) {  // folded nodes with several children keep no end
      auto e = n.end();
      if (b.line == e.line) length = static_cast<std::uint32_t>(e.column - b.column);
    }
    return Span{file_, static_cast<std::uint32_t>(b.line), static_cast<std::uint32_t>(b.column),
                length};
  }

  // An expression; `depth` is the depth of the tree above it, bounded by kMaxExprDepth.
  ast::Expr expr(const pt::node& n, std::size_t depth = 0) const {
    ast::Expr e;
    if (depth > kMaxExprDepth) return too_deep(n);
    e.span = span(n);
    if (n.is_type<g::number>()) {
      e.kind = ast::Expr::Kind::Number;
      e.text = n.string();
      e.number = std::strtod(e.text.c_str(), nullptr);
    } else if (n.is_type<g::variable>()) {
      e.kind = ast::Expr::Kind::Variable;
      e.text = n.string();
    } else if (n.is_type<g::call>() || n.is_type<g::table_index>()) {
      e.kind = n.is_type<g::call>() ? ast::Expr::Kind::Call : ast::Expr::Kind::Index;
      e.text = n.children.front()->string();
      e.span = span(*n.children.front());
      for (std::size_t i = 1; i < n.children.size(); ++i)
        e.args.push_back(expr(*n.children[i], depth + 1));
    } else if (n.is_type<g::unary>()) {
      e.kind = ast::Expr::Kind::Unary;
      e.text.assign(1, n.children[0]->is_type<g::op_neg>() ? '-' : '!');
      e.span = span(*n.children[0]);
      e.args.push_back(expr(*n.children[1], depth + 1));
    } else if (n.is_type<g::expr>()) {
      e.kind = ast::Expr::Kind::Conditional;
      for (const auto& c : n.children) e.args.push_back(expr(*c, depth + 1));
    } else {
      // A binary level: operand (operator operand)*, folded to the left; '^' to the right
      // (the grammar nests it already). The folded tree is as deep as the operators are many.
      std::size_t operators = n.children.size() / 2;
      if (depth + operators > kMaxExprDepth) return too_deep(n);
      ast::Expr acc = expr(*n.children[0], depth + operators);
      for (std::size_t i = 1; i + 1 < n.children.size(); i += 2) {
        ast::Expr b;
        b.kind = ast::Expr::Kind::Binary;
        b.text = n.children[i]->string();
        b.span = span(*n.children[i]);
        b.args.push_back(std::move(acc));
        b.args.push_back(expr(*n.children[i + 1], depth + operators));
        acc = std::move(b);
      }
      return acc;
    }
    return e;
  }

  ast::Expr too_deep(const pt::node& n) const {
    diagnostics_.error(span(n), fmt::format("expression too long or nested too deeply (more "
                                            "than {} levels)",
                                            kMaxExprDepth));
    return ast::Expr::make_number(0, span(n));
  }

  // Splits a symbol node into module names with their spans; false on a bad name run.
  bool names_of(const pt::node& symbol, std::vector<std::pair<std::string, Span>>& out) const {
    std::string text = symbol.string();
    Span s = span(symbol);
    if (!std::isalpha(static_cast<unsigned char>(text[0]))) {
      out.emplace_back(text, s);
      return true;
    }
    NameRunSplit split = split_name_run(text, names_);
    if (split.bad) {
      Span at = s;
      at.column += static_cast<std::uint32_t>(*split.bad);
      at.length = 1;
      diagnostics_.error(at, fmt::format("'{}' cannot start a module name in '{}' (declare "
                                         "multi-letter modules with 'module')",
                                         text[*split.bad], text));
      return false;
    }
    std::size_t offset = 0;
    for (std::size_t len : split.lengths) {
      Span part = s;
      part.column += static_cast<std::uint32_t>(offset);
      part.length = static_cast<std::uint32_t>(len);
      out.emplace_back(text.substr(offset, len), part);
      offset += len;
    }
    return true;
  }

  std::vector<ast::Module> modules(const pt::node& sequence) const {
    std::vector<ast::Module> out;
    for (const auto& m : sequence.children) {
      std::vector<std::pair<std::string, Span>> parts;
      if (!names_of(*m->children.front(), parts)) continue;
      for (auto& [name, s] : parts) out.push_back(ast::Module{std::move(name), s, {}});
      for (std::size_t i = 1; i < m->children.size(); ++i)
        out.back().args.push_back(expr(*m->children[i]));
    }
    return out;
  }

  std::vector<ast::Pattern> patterns(const pt::node& pattern) const {
    std::vector<ast::Pattern> out;
    for (const auto& m : pattern.children) {
      if (m->is_type<g::no_context>()) continue;
      std::vector<std::pair<std::string, Span>> parts;
      if (!names_of(*m->children.front(), parts)) continue;
      for (auto& [name, s] : parts) out.push_back(ast::Pattern{std::move(name), s, {}});
      for (std::size_t i = 1; i < m->children.size(); ++i)
        out.back().formals.push_back(ast::Formal{m->children[i]->string(), span(*m->children[i])});
    }
    return out;
  }

  ast::Production production(const pt::node& n) const {
    ast::Production p;
    // Whether the predecessor's pattern already reported a bad name run (then an empty
    // predecessor is not reported again).
    std::size_t errors = diagnostics_.error_count();
    std::vector<ast::Pattern> first = patterns(*n.children[0]);
    bool pred_reported = diagnostics_.error_count() != errors;
    std::vector<ast::Pattern> pred = first;
    for (std::size_t i = 1; i < n.children.size(); ++i) {
      const pt::node& c = *n.children[i];
      if (c.is_type<g::lhs_left>()) {
        p.left = std::move(first);
        errors = diagnostics_.error_count();
        pred = patterns(*c.children[0]);
        pred_reported = diagnostics_.error_count() != errors;
      } else if (c.is_type<g::lhs_right>()) {
        p.right = patterns(*c.children[0]);
      } else if (c.is_type<g::condition>()) {
        if (!c.children.empty()) p.condition = expr(*c.children[0]);
      } else if (c.is_type<g::successor>()) {
        p.successor = modules(c);
      } else if (c.is_type<g::probability>()) {
        p.probability = expr(*c.children[0]);
      }
    }
    if (pred.size() != 1) {
      Span at = pred.empty() ? span(n) : pred[1].span;
      if (!pred.empty() || !pred_reported)
        diagnostics_.error(at, pred.empty() ? "expected a predecessor module"
                                            : fmt::format("the predecessor must be one module, "
                                                          "found {}",
                                                          pred.size()));
      if (!pred.empty()) p.predecessor = pred.front();
    } else {
      p.predecessor = pred.front();
    }
    return p;
  }

  ast::StatementBody body(const pt::node& n) const {
    auto child = [&](std::size_t i) -> const pt::node& { return *n.children.at(i); };
    if (n.is_type<g::lsystem_statement>()) return ast::LsystemName{child(0).string()};
    if (n.is_type<g::define_statement>()) {
      ast::Define d;
      d.name = child(0).string();
      d.name_span = span(child(0));
      const pt::node& v = child(1);
      if (v.is_type<g::table>()) {
        d.is_table = true;
        for (const auto& c : v.children) d.values.push_back(expr(*c));
      } else {
        d.values.push_back(expr(v));
      }
      return d;
    }
    if (n.is_type<g::derivation_length_statement>()) return ast::DerivationLength{expr(child(0))};
    if (n.is_type<g::axiom_statement>()) return ast::Axiom{modules(child(0))};
    if (n.is_type<g::seed_statement>()) return ast::Seed{expr(child(0))};
    if (n.is_type<g::angle_statement>()) return ast::Angle{expr(child(0))};
    if (n.is_type<g::ignore_statement>() || n.is_type<g::consider_statement>()) {
      ast::SymbolList l;
      l.consider = n.is_type<g::consider_statement>();
      for (const auto& s : child(0).children) {
        std::vector<std::pair<std::string, Span>> parts;
        if (!names_of(*s, parts)) continue;
        for (auto& [name, sp] : parts) l.symbols.push_back(ast::Pattern{name, sp, {}});
      }
      return l;
    }
    if (n.is_type<g::module_statement>()) {
      ast::ModuleDecl d;
      for (const auto& m : n.children) {
        ast::Pattern p{m->children[0]->string(), span(*m->children[0]), {}};
        for (std::size_t i = 1; i < m->children.size(); ++i)
          p.formals.push_back(ast::Formal{m->children[i]->string(), span(*m->children[i])});
        d.modules.push_back(std::move(p));
      }
      return d;
    }
    if (n.is_type<g::include_statement>()) return ast::Include{child(0).string(), span(child(0))};
    if (n.is_type<g::section_statement>()) {
      std::string s = child(0).string();
      return ast::SectionStart{s == "productions"     ? ast::Section::Productions
                               : s == "decomposition" ? ast::Section::Decomposition
                                                      : ast::Section::Interpretation};
    }
    if (n.is_type<g::maximum_depth_statement>()) return ast::MaximumDepth{expr(child(0))};
    if (n.is_type<g::end_statement>()) return ast::EndLsystem{};
    if (n.is_type<g::tropism_statement>()) {
      ast::Tropism t;
      ast::Expr* slots[] = {&t.x, &t.y, &t.z, &t.e};
      for (std::size_t i = 0; i < 4; ++i) {
        const pt::node& v = child(i);
        std::string text = v.string();
        bool negative = text[0] == '-';
        std::size_t b = negative ? text.find_first_not_of(" \t\n", 1) : 0;
        std::string value = text.substr(b);
        ast::Expr e = std::isalpha(static_cast<unsigned char>(value[0]))
                          ? ast::Expr::make_variable(value, span(v))
                          : ast::Expr::make_number(std::strtod(value.c_str(), nullptr), span(v));
        if (std::isdigit(static_cast<unsigned char>(value[0])) || value[0] == '.') e.text = value;
        if (negative) {
          ast::Expr u;
          u.kind = ast::Expr::Kind::Unary;
          u.text = "-";
          u.span = span(v);
          u.args.push_back(std::move(e));
          e = std::move(u);
        }
        *slots[i] = std::move(e);
      }
      return t;
    }
    return production(n);
  }

 private:
  std::uint32_t file_;
  const DeclaredNames& names_;
  Diagnostics& diagnostics_;
};

}  // namespace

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

ast::File Parser::build(std::size_t parsed, const DeclaredNames& names) {
  const ParsedFile& pf = *files_.at(parsed);
  Builder builder(pf.file, names, diagnostics_);
  ast::File file;
  for (const LogicalStatement& st : pf.statements) {
    if (!st.tree || st.tree->children.empty()) continue;
    const pt::node& n = *st.tree->children.front();
    ast::Statement s{builder.body(n), builder.span(n), st.lines_before, st.comment};
    s.span.length = 0;
    file.statements.push_back(std::move(s));
  }
  file.trailing_lines = pf.trailing_lines;
  return file;
}

}  // namespace lsys
