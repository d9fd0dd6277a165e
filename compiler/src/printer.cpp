#include "lsys/compiler/printer.hpp"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

#include "lsys/ir/turtle_alphabet.hpp"

namespace lsys {

namespace {

// open + inner + close.
std::string enclose(const char* open, const std::string& inner, const char* close) {
  std::string s(open);
  s.append(inner);
  s.append(close);
  return s;
}

int precedence(const ast::Expr& e) {
  using K = ast::Expr::Kind;
  switch (e.kind) {
    case K::Conditional: return 1;
    case K::Unary: return 8;
    case K::Binary: {
      const std::string& op = e.text;
      if (op == "||") return 2;
      if (op == "&&") return 3;
      if (op == "==" || op == "!=") return 4;
      if (op == "<" || op == "<=" || op == ">" || op == ">=") return 5;
      if (op == "+" || op == "-") return 6;
      if (op == "*" || op == "/" || op == "%") return 7;
      return 9;  // ^
    }
    case K::Number: return e.number < 0 ? 8 : 10;
    default: return 10;
  }
}

std::string wrap(const ast::Expr& e, bool parens) {
  std::string s = print_expr(e);
  return parens ? enclose("(", s, ")") : s;
}

std::string join(const std::vector<ast::Expr>& args) {
  std::string s;
  for (std::size_t i = 0; i < args.size(); ++i) s += (i ? ", " : "") + print_expr(args[i]);
  return s;
}

bool letter_initial(const std::string& name) {
  return !name.empty() && std::isalpha(static_cast<unsigned char>(name[0])) != 0;
}

// A module name as .lsys text: as it is where the grammar reads it so (the turtle's symbols,
// '@' and letters, a name), else between backquotes.
std::string spelled(const std::string& name) {
  const auto all = [&](std::size_t from, auto pred) {
    return std::all_of(name.begin() + static_cast<std::ptrdiff_t>(from), name.end(),
                       [&](char c) { return pred(static_cast<unsigned char>(c)) != 0; });
  };
  const auto word = [](int c) { return std::isalnum(c) != 0 || c == '_'; };
  if (ir::find_turtle_symbol(name) != nullptr ||
      (name.size() > 1 && name[0] == '@' && all(1, [](int c) { return std::isalpha(c); })) ||
      (letter_initial(name) && all(0, word)))
    return name;
  return "`" + name + "`";
}

// Parameterless modules are written without spaces ("F[+F]F", "Fl+Fr+") where the text
// splits back into the same modules; a run of names that would split otherwise ("A" "B"
// with "AB" declared), and an '@' name before a name, are separated by spaces. A sequence
// with parameters is written with a space between modules, as in ABOP's listings.
template <typename M, typename ArgsText>
std::string sequence(const std::vector<M>& ms, const DeclaredNames& names, ArgsText args) {
  std::string out;
  bool spaced = false;
  for (const M& m : ms) spaced = spaced || !args(m).empty();
  if (spaced) {
    for (std::size_t i = 0; i < ms.size(); ++i) {
      if (i) out += ' ';
      out += spelled(ms[i].name) + args(ms[i]);
    }
    return out;
  }
  for (std::size_t i = 0; i < ms.size();) {
    if (!letter_initial(ms[i].name)) {
      if (i && ms[i - 1].name[0] == '@' && ms[i].name[0] == '@') out += ' ';
      out += spelled(ms[i].name);
      if (ms[i].name[0] == '@' && i + 1 < ms.size() && letter_initial(ms[i + 1].name)) out += ' ';
      ++i;
      continue;
    }
    std::size_t j = i;
    std::string run;
    std::vector<std::size_t> lengths;
    for (; j < ms.size() && letter_initial(ms[j].name); ++j) {
      run += ms[j].name;
      lengths.push_back(ms[j].name.size());
    }
    NameRunSplit split = split_name_run(run, names);
    if (!split.bad && split.lengths == lengths) {
      out += run;
    } else {
      for (std::size_t k = i; k < j; ++k) out += (k > i ? " " : "") + ms[k].name;
    }
    i = j;
  }
  return out;
}

std::string module_args(const ast::Module& m) {
  return m.args.empty() ? std::string() : enclose("(", join(m.args), ")");
}

std::string formals(const ast::Pattern& p) {
  if (p.formals.empty()) return {};
  std::string s = "(";
  for (std::size_t i = 0; i < p.formals.size(); ++i) s += (i ? ", " : "") + p.formals[i].name;
  return s + ")";
}

std::string modules(const std::vector<ast::Module>& ms, const DeclaredNames& names) {
  return sequence(ms, names, module_args);
}

std::string patterns(const std::vector<ast::Pattern>& ps, const DeclaredNames& names) {
  return sequence(ps, names, formals);
}

std::string section_name(ast::Section s) {
  switch (s) {
    case ast::Section::Productions: return "productions";
    case ast::Section::Interpretation: return "interpretation";
    case ast::Section::Decomposition: return "decomposition";
  }
  return "";
}

}  // namespace

std::string print_number(double v) {
  return fmt::format("{}", v);
}

std::string print_expr(const ast::Expr& e) {
  using K = ast::Expr::Kind;
  switch (e.kind) {
    case K::Number: return print_number(e.number);
    case K::Variable: return e.text;
    case K::Index: return e.text + enclose("[", print_expr(e.args[0]), "]");
    case K::Call: return e.text + enclose("(", join(e.args), ")");
    case K::Unary: {
      const ast::Expr& a = e.args[0];
      return e.text + wrap(a, precedence(a) <= 8);
    }
    case K::String: return "\"" + e.text + "\"";
    case K::Conditional:
      return wrap(e.args[0], precedence(e.args[0]) <= 1) + " ? " + print_expr(e.args[1]) + " : " +
             print_expr(e.args[2]);
    case K::Binary: {
      int p = precedence(e);
      const ast::Expr& l = e.args[0];
      const ast::Expr& r = e.args[1];
      bool tight = e.text == "*" || e.text == "/" || e.text == "%" || e.text == "^";
      std::string op = tight ? e.text : " " + e.text + " ";
      if (e.text == "^") return wrap(l, precedence(l) <= p) + op + wrap(r, precedence(r) < 8);
      return wrap(l, precedence(l) < p) + op + wrap(r, precedence(r) <= p);
    }
  }
  return {};
}

std::string print_production(const ast::Production& p, const DeclaredNames& names) {
  std::string s;
  if (!p.left.empty()) s += patterns(p.left, names) + " < ";
  s += spelled(p.predecessor.name);
  s += formals(p.predecessor);
  if (!p.right.empty()) s += " > " + patterns(p.right, names);
  if (p.condition) s += " : " + print_expr(*p.condition);
  s += " -->";
  if (!p.successor.empty()) s += " " + modules(p.successor, names);
  if (p.probability) s += " : " + print_expr(*p.probability);
  return s;
}

std::string print_statement(const ast::StatementBody& body, const DeclaredNames& names) {
  return std::visit(
      [&](const auto& s) -> std::string {
        using T = std::decay_t<decltype(s)>;
        if constexpr (std::is_same_v<T, ast::LsystemName>) return "lsystem: " + s.name;
        if constexpr (std::is_same_v<T, ast::Define>)
          return enclose("define ", s.name, " = ") +
                 (s.is_table ? enclose("[", join(s.values), "]") : print_expr(s.values.front()));
        if constexpr (std::is_same_v<T, ast::DerivationLength>)
          return "derivation length: " + print_expr(s.value);
        if constexpr (std::is_same_v<T, ast::Axiom>) {
          std::string m = modules(s.modules, names);
          return m.empty() ? "axiom:" : "axiom: " + m;
        }
        if constexpr (std::is_same_v<T, ast::Seed>) return "seed: " + print_expr(s.value);
        if constexpr (std::is_same_v<T, ast::Angle>) return "angle: " + print_expr(s.value);
        if constexpr (std::is_same_v<T, ast::SymbolList>) {
          return std::string(s.consider ? "consider: " : "ignore: ") + patterns(s.symbols, names);
        }
        if constexpr (std::is_same_v<T, ast::ModuleDecl>) {
          std::string out = "module ";
          for (std::size_t i = 0; i < s.modules.size(); ++i)
            out += (i ? ", " : "") + s.modules[i].name + formals(s.modules[i]);
          return out;
        }
        if constexpr (std::is_same_v<T, ast::Include>) return "include \"" + s.path + "\"";
        if constexpr (std::is_same_v<T, ast::SectionStart>) return section_name(s.section) + ":";
        if constexpr (std::is_same_v<T, ast::MaximumDepth>)
          return "maximum depth: " + print_expr(s.value);
        if constexpr (std::is_same_v<T, ast::EndLsystem>) return "endlsystem";
        if constexpr (std::is_same_v<T, ast::Tropism>)
          return "tropism: " + print_expr(s.x) + " " + print_expr(s.y) + " " + print_expr(s.z) +
                 ", " + print_expr(s.e);
        if constexpr (std::is_same_v<T, ast::Production>) return print_production(s, names);
      },
      body);
}

std::string print(const ast::File& file, const DeclaredNames& names) {
  std::string out;
  auto lines = [&](const std::vector<ast::Line>& ls) {
    for (const ast::Line& l : ls) {
      if (l.blank) {
        if (out.size() >= 2 && out.compare(out.size() - 2, 2, "\n\n") != 0) out += '\n';
      } else {
        out += l.comment.empty() ? "#\n" : "# " + l.comment + "\n";
      }
    }
  };
  // Trailing comments of consecutive statements line up, two spaces after the longest.
  const auto& sts = file.statements;
  std::vector<std::string> code;
  for (const ast::Statement& st : sts) code.push_back(print_statement(st.body, names));
  for (std::size_t i = 0; i < sts.size();) {
    std::size_t j = i + 1;
    if (!sts[i].comment.empty())
      while (j < sts.size() && !sts[j].comment.empty() && sts[j].lines_before.empty()) ++j;
    std::size_t width = 0;
    for (std::size_t k = i; k < j; ++k) width = std::max(width, code[k].size());
    for (std::size_t k = i; k < j; ++k) {
      lines(sts[k].lines_before);
      out += code[k];
      if (!sts[k].comment.empty())
        out += std::string(width - code[k].size() + 2, ' ') + "# " + sts[k].comment;
      out += '\n';
    }
    i = j;
  }
  lines(file.trailing_lines);
  while (out.size() >= 2 && out.compare(out.size() - 2, 2, "\n\n") == 0) out.pop_back();
  return out;
}

}  // namespace lsys
