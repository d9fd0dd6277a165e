// The AST builder of the front end: PEGTL parse trees → AST statements with source spans.
// Name runs are split into modules by the declared multi-letter names; an expression deeper
// than kMaxExprDepth is reported instead of built, so that no pass recurses without bound.
#include <cctype>
#include <cstdlib>

#include <fmt/format.h>

#include "front.hpp"
#include "lsys/grammar/grammar.hpp"

namespace lsys {

namespace g = grammar;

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

// Bounds the recursion of every pass over an expression.
constexpr std::size_t kMaxExprDepth = 1000;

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
    if (text[0] == '`') {
      out.emplace_back(text.substr(1, text.size() - 2), s);
      return true;
    }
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
    if (n.is_type<g::tropism_statement>()) return tropism(n);
    return production(n);
  }

  // tropism: X Y Z, E      (each value a number or a name, with an optional '-')
  ast::Tropism tropism(const pt::node& n) const {
    ast::Tropism t;
    ast::Expr* slots[] = {&t.x, &t.y, &t.z, &t.e};
    for (std::size_t i = 0; i < 4; ++i) {
      const pt::node& v = *n.children.at(i);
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

 private:
  std::uint32_t file_;
  const DeclaredNames& names_;
  Diagnostics& diagnostics_;
};

}  // namespace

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
