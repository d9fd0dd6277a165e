// A cpfg file as .lsys text: its AST printed by the canonical printer, where nothing in it
// needs what only cpfg's derivation does.
#include <algorithm>
#include <filesystem>
#include <set>

#include <fmt/format.h>

#include "lsys/compiler/compile.hpp"
#include "lsys/compiler/printer.hpp"
#include "lsys/ir/turtle_alphabet.hpp"

namespace lsys {

namespace {

class Obstacles {
 public:
  explicit Obstacles(Diagnostics& d) : d_(d) {}

  void expr(const ast::Expr& e, const std::vector<ast::Pattern>* formals) {
    using K = ast::Expr::Kind;
    if (e.kind == K::Variable && !is_formal(e.text, formals) && variables_.insert(e.text).second)
      cannot(e.span, fmt::format("cpfg's variable '{}'", e.text));
    if (e.kind == K::String) cannot(e.span, "a string (printf's format)");
    if (e.kind == K::Call &&
        (e.text == "func" || e.text == "tfunc" || e.text == "printf" || e.text == "srand"))
      cannot(e.span, fmt::format("cpfg's function '{}'", e.text));
    if (e.kind == K::Call && (e.text == "rand" || e.text == "nrand") && !warned_random_) {
      warned_random_ = true;
      d_.warning(e.span,
                 "lsys draws its own random numbers: ran() and nran() give other values "
                 "than cpfg's");
    }
    for (const ast::Expr& a : e.args) expr(a, formals);
  }

  void module_names(const std::vector<ast::Module>& ms) {
    for (const ast::Module& m : ms) name(m.name, m.span);
  }
  void pattern_names(const std::vector<ast::Pattern>& ps) {
    for (const ast::Pattern& m : ps) name(m.name, m.span);
  }

  void production(const ast::Production& p) {
    std::vector<ast::Pattern> formals = p.left;
    formals.push_back(p.predecessor);
    formals.insert(formals.end(), p.predecessor_rest.begin(), p.predecessor_rest.end());
    formals.insert(formals.end(), p.right.begin(), p.right.end());
    if (!p.predecessor_rest.empty())
      cannot(p.predecessor_rest.front().span, "a predecessor of several modules");
    if (!p.before.empty() || !p.after.empty())
      cannot((p.before.empty() ? p.after : p.before).front().span, "a statement block");
    pattern_names(formals);
    if (p.condition) expr(*p.condition, &formals);
    if (p.probability) expr(*p.probability, &formals);
    module_names(p.successor);
    for (const ast::Module& m : p.successor)
      for (const ast::Expr& a : m.args) expr(a, &formals);
  }

  void block(const std::vector<ast::Code>& code) {
    if (!code.empty()) cannot(code.front().span, "a statement block");
  }

  void cannot(Span at, const std::string& what) {
    d_.error(at, fmt::format("cannot be written in .lsys: {}", what));
  }

 private:
  static bool is_formal(const std::string& name, const std::vector<ast::Pattern>* formals) {
    if (formals == nullptr) return false;
    for (const ast::Pattern& p : *formals)
      for (const ast::Formal& f : p.formals)
        if (f.name == name) return true;
    return false;
  }

  void name(const std::string& n, Span at) {
    const ir::TurtleSymbol* t = ir::find_turtle_symbol(n);
    if (t != nullptr && ir::is_query(t->action))
      cannot(at, fmt::format("'{}' answers in cpfg's frame (heading +Y), not in .lsys's", n));
    if (n.find('`') != std::string::npos) cannot(at, fmt::format("the module name '{}'", n));
  }

  Diagnostics& d_;
  bool warned_random_ = false;
  std::set<std::string, std::less<>> variables_;  // reported once each
};

}  // namespace

Conversion convert_cpfg(const std::string& path, const CompileOptions& options) {
  Conversion out;
  CompileOptions o = options;
  o.dialect = Dialect::Cpfg;
  Compilation c = compile_file(path, o);
  if (!c.unreadable.empty() || !c.program) {
    out.sources = std::move(c.sources);
    out.diagnostics = std::move(c.diagnostics);
    out.unreadable = std::move(c.unreadable);
    return out;
  }
  ParsedSource parsed = parse_file(path, o);
  out.sources = std::move(parsed.sources);
  out.diagnostics = std::move(parsed.diagnostics);
  Obstacles obstacles(out.diagnostics);
  const ast::Blocks& b = parsed.file.blocks;
  for (const auto* code : {&b.start, &b.end, &b.start_each, &b.end_each}) obstacles.block(*code);
  const ir::Program& p = *c.program;
  bool right_contexts = false;
  for (const ir::Rule& r : p.productions.rules) right_contexts = right_contexts || !r.right.empty();
  ast::Section section = ast::Section::Productions;
  for (const ast::Statement& st : parsed.file.statements) {
    if (const auto* s = std::get_if<ast::SectionStart>(&st.body)) section = s->section;
    if (std::holds_alternative<ast::Seed>(st.body) && section == ast::Section::Interpretation)
      obstacles.cannot(st.span, "the homomorphism's own seed");
    else if (std::holds_alternative<ast::Seed>(st.body))
      out.diagnostics.warning(st.span,
                              "lsys draws its own random choices: the converted "
                              "grammar is stochastic as this one, with other draws");
    if (const auto* l = std::get_if<ast::LsystemName>(&st.body); l && l->sub)
      obstacles.cannot(st.span, "a second L-system (cpfg's sub-L-systems)");
    if (const auto* a = std::get_if<ast::Axiom>(&st.body)) {
      obstacles.module_names(a->modules);
      for (const ast::Module& m : a->modules)
        for (const ast::Expr& e : m.args) obstacles.expr(e, nullptr);
    }
    if (const auto* pr = std::get_if<ast::Production>(&st.body)) obstacles.production(*pr);
    if (std::holds_alternative<ast::SymbolList>(st.body) && right_contexts &&
        (p.skipped_in_context[p.left_bracket] || p.skipped_in_context[p.right_bracket]))
      out.diagnostics.error(st.span,
                            "cannot be written in .lsys: this list leaves out the "
                            "brackets, so cpfg's right contexts walk through branches "
                            "(.lsys's never do)");
  }
  if (out.diagnostics.has_errors()) return out;
  // The angle of `+ - & ^ / \` is the view file's (45 without one): written out, since
  // .lsys's own default is 90. The view file's other drawing settings stay in cpfg's files.
  std::vector<ast::Statement>& st = parsed.file.statements;
  const auto axiom = std::find_if(st.begin(), st.end(), [](const ast::Statement& s) {
    return std::holds_alternative<ast::Axiom>(s.body);
  });
  ast::Statement angle{ast::Angle{ast::Expr::make_number(p.angle)}, {}, {}, {}};
  angle.comment = p.view.has_view_file ? "from the view file" : "cpfg's, without a view file";
  st.insert(axiom, std::move(angle));
  parsed.file.statements.front().lines_before.push_back(
      ast::Line{false, fmt::format("Converted from the cpfg file {} by lsys convert",
                                   std::filesystem::path(path).filename().string())});
  out.text = print(parsed.file, {});
  return out;
}

}  // namespace lsys
