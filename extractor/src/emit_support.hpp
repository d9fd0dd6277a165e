// What the two emitters share: AST building blocks, numbers rounded for printing, the header
// of comments (provenance and the paper's Table 4 figures) and the counts of a grammar.
#pragma once

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <fmt/format.h>

#include "lsys/compiler/ast.hpp"
#include "lsys/extractor/emit.hpp"
#include "lsys/extractor/tree.hpp"

namespace lsys::extract::emit {

// The double nearest to the decimal `text`, with −0 made 0.
inline double parse_decimal(const std::string& text) {
  double v = 0;
  std::from_chars(text.data(), text.data() + text.size(), v);
  return v + 0.0;
}

// `v` rounded to `decimals` decimals, or to `digits` significant digits: the printer's
// shortest round-trip form then writes at most that many.
inline double fixed(double v, int decimals) {
  return parse_decimal(fmt::format("{:.{}f}", v, decimals));
}
inline double significant(double v, int digits) {
  return parse_decimal(fmt::format("{:.{}g}", v, digits));
}

inline ast::Expr num(double v) {
  return ast::Expr::make_number(v);
}
inline ast::Expr var(std::string name) {
  return ast::Expr::make_variable(std::move(name));
}
inline ast::Expr bin(std::string op, ast::Expr lhs, ast::Expr rhs) {
  return ast::Expr::make_binary(std::move(op), std::move(lhs), std::move(rhs));
}
// table[index]
inline ast::Expr at(std::string table, ast::Expr index) {
  ast::Expr e;
  e.kind = ast::Expr::Kind::Index;
  e.text = std::move(table);
  e.args.push_back(std::move(index));
  return e;
}

inline ast::Module module(std::string name, std::vector<ast::Expr> args = {}) {
  return ast::Module{std::move(name), {}, std::move(args)};
}

inline ast::Pattern pattern(std::string name, const std::vector<std::string>& formals) {
  ast::Pattern p{std::move(name), {}, {}};
  for (const std::string& f : formals) p.formals.push_back(ast::Formal{f, {}});
  return p;
}

inline ast::Production production(ast::Pattern predecessor, std::optional<ast::Expr> condition,
                                  std::vector<ast::Module> successor,
                                  std::optional<ast::Expr> probability = std::nullopt) {
  ast::Production p;
  p.predecessor = std::move(predecessor);
  p.condition = std::move(condition);
  p.successor = std::move(successor);
  p.probability = std::move(probability);
  return p;
}

inline ast::Line comment_line(std::string text) {
  return ast::Line{false, std::move(text)};
}
inline ast::Line blank_line() {
  return ast::Line{true, {}};
}

// A statement with a trailing comment.
inline ast::Statement statement(ast::StatementBody body, std::string comment = {}) {
  return ast::Statement{std::move(body), {}, {}, std::move(comment)};
}
// A statement with its comment on the line above (for long lines such as tables).
inline ast::Statement commented_above(ast::StatementBody body, std::string comment) {
  return ast::Statement{std::move(body), {}, {comment_line(std::move(comment))}, {}};
}

inline ast::Statement define(std::string name, double value, std::string comment) {
  return statement(ast::Define{std::move(name), {}, false, {num(value)}}, std::move(comment));
}

inline ast::Statement table(std::string name, const std::vector<double>& values,
                            std::string comment) {
  ast::Define d{std::move(name), {}, true, {}};
  for (double v : values) d.values.push_back(num(v));
  return commented_above(std::move(d), std::move(comment));
}

// Appends a group of statements, a blank line above it.
inline void append(std::vector<ast::Statement>& to, std::vector<ast::Statement> group) {
  if (group.empty()) return;
  std::vector<ast::Line>& before = group.front().lines_before;
  before.insert(before.begin(), blank_line());
  for (ast::Statement& s : group) to.push_back(std::move(s));
}

inline int layers(const Tree& tree) {
  int n = 0;
  for (const TopoNode& node : tree.nodes) n = std::max(n, node.layer);
  return n;
}

// The paper's Table 4 for one grammar (the productions are counted in Grammar): branches are
// the segments L_ij, nodes the topological nodes N_ij, growth units the F steps the grammar
// draws when derived.
struct Figures {
  std::size_t branches = 0;
  int layers = 0;
  std::size_t nodes = 0;
  std::size_t skeleton_nodes = 0;
  std::size_t growth_units = 0;
};

inline Figures measured_figures(const Tree& tree, std::size_t growth_units) {
  return Figures{tree.segments.size(), layers(tree), tree.nodes.size(), tree.skeleton.size(),
                 growth_units};
}

// The cloud's file name made an L-system name: letters, digits and '_', starting with a letter.
inline std::string lsystem_name(const std::string& source) {
  std::string name = std::filesystem::path(source).stem().string();
  for (char& c : name)
    if (std::isalnum(static_cast<unsigned char>(c)) == 0) c = '_';
  if (name.empty()) return "tree";
  if (std::isalpha(static_cast<unsigned char>(name[0])) == 0) name = "tree_" + name;
  return name;
}

inline std::size_t count_productions(const std::vector<ast::Statement>& statements) {
  return static_cast<std::size_t>(std::count_if(
      statements.begin(), statements.end(),
      [](const ast::Statement& s) { return std::holds_alternative<ast::Production>(s.body); }));
}

// The modules of the axiom and of every successor.
inline std::size_t count_symbols(const std::vector<ast::Statement>& statements) {
  std::size_t n = 0;
  for (const ast::Statement& s : statements) {
    if (const auto* a = std::get_if<ast::Axiom>(&s.body)) n += a->modules.size();
    if (const auto* p = std::get_if<ast::Production>(&s.body)) n += p->successor.size();
  }
  return n;
}

// The comments that open a grammar: where it came from and how (`about`, a line each), its
// Table 4 figures and its size against the skeleton's.
inline std::vector<ast::Line> header(const Provenance& from, const std::string& mode,
                                     const std::vector<std::string>& about, const Figures& f,
                                     const Grammar& g) {
  std::string options;
  for (const std::string& o : from.options) options += (options.empty() ? "" : ", ") + o;
  std::vector<ast::Line> lines{
      comment_line(fmt::format("lsys extract, {} mode: {} ({} points)", mode,
                               from.source.empty() ? "(no file)" : from.source, from.points)),
      comment_line("options: " + (options.empty() ? std::string("(defaults)") : options))};
  for (const std::string& a : about) lines.push_back(comment_line(a));
  lines.push_back(comment_line(
      fmt::format("Table 4: branches {}, layers {}, nodes {}, growth units {}, productions {}",
                  f.branches, f.layers, f.nodes, f.growth_units, g.productions)));
  lines.push_back(comment_line(
      "(branches: segments L_ij; nodes: topological nodes N_ij; growth units: F steps drawn)"));
  lines.push_back(
      comment_line(fmt::format("size: {} productions and {} symbols for {} skeleton nodes",
                               g.productions, g.symbols, f.skeleton_nodes)));
  lines.push_back(blank_line());
  return lines;
}

// The grammar of `statements` (the first one is the `lsystem:` line) with its header.
inline Grammar finish(std::vector<ast::Statement> statements, const Figures& figures,
                      const Provenance& from, const std::string& mode,
                      const std::vector<std::string>& about) {
  Grammar g;
  g.productions = count_productions(statements);
  g.symbols = count_symbols(statements);
  g.layers = figures.layers;
  std::vector<ast::Line> lines = header(from, mode, about, figures, g);
  std::vector<ast::Line>& before = statements.front().lines_before;
  before.insert(before.begin(), lines.begin(), lines.end());
  g.file.statements = std::move(statements);
  return g;
}

}  // namespace lsys::extract::emit
