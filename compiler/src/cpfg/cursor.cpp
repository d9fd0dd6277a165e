#include "cursor.hpp"

#include <cctype>
#include <cstdlib>

#include <fmt/format.h>

namespace lsys::cpfg {

namespace {

// As the .lsys builder's bound: no pass recurses deeper than this over an expression.
constexpr int kMaxDepth = 1000;
// Nesting (parentheses, calls, subscripts, unary operators): each level is about ten frames
// of the descent, so it is bounded lower.
constexpr int kMaxNesting = 200;

bool alpha(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) != 0;
}
bool digit(char c) {
  return std::isdigit(static_cast<unsigned char>(c)) != 0;
}
bool word_char(char c) {
  return alpha(c) || digit(c) || c == '_';
}

// What cpfg reads in a module string as something other than a module.
bool module_char(char c) {
  return c != '\0' && c != '<' && c != '>' && c != ':' && c != '*' && c != ' ' && c != '\t' &&
         c != '\n' && c != '\r' && c != '(' && c != ')';
}

// cpfg's turtle reads `@` and a function letter as one command, and a second letter after
// these function letters when the first carries no parameters (`@Gs`, `@Tf`, `@PS`).
bool takes_sub_letter(char c) {
  return std::string_view("PTGmDb").find(c) != std::string_view::npos;
}

ast::Expr number(double v, Span at) {
  return ast::Expr::make_number(v, at);
}

ast::Expr op(std::string name, ast::Expr a, ast::Expr b, Span at) {
  ast::Expr e = ast::Expr::make_binary(std::move(name), std::move(a), std::move(b));
  e.span = at;
  return e;
}

ast::Expr call_of(std::string name, std::vector<ast::Expr> args, Span at) {
  ast::Expr e;
  e.kind = ast::Expr::Kind::Call;
  e.text = std::move(name);
  e.span = at;
  e.args = std::move(args);
  return e;
}

// Degrees to radians and back, as cpfg's trigonometry works in degrees (cpfg has no `pi`: a
// variable of that name is the user's).
constexpr double kRadiansPerDegree = 0.017453292519943295;
constexpr double kDegreesPerRadian = 57.295779513082323;

// cpfg's functions that lsys does not evaluate yet, with what they need.
constexpr std::string_view kUnsupported[] = {"inblob",
                                             "play",
                                             "Display",
                                             "SetDerivationLength",
                                             "GetDerivationLength",
                                             "vvXmin",
                                             "vvXmax",
                                             "vvYmin",
                                             "vvYmax",
                                             "vvZmin",
                                             "vvZmax",
                                             "vvScale",
                                             "atan2"};

}  // namespace

Span Cursor::span(std::size_t begin, std::size_t end) const {
  if (line_.origin.empty()) return Span{};
  begin = std::min(begin, line_.origin.size() - 1);
  end = std::min(std::max(end, begin + 1), line_.origin.size());
  Span s = line_.origin[begin];
  const Span& last = line_.origin[end - 1];
  if (last.file == s.file && last.line == s.line && last.column >= s.column)
    s.length = last.column - s.column + 1;
  return s;
}

void Cursor::error(Span at, std::string message) {
  if (failed_) return;
  failed_ = true;
  d_.error(at, std::move(message));
}

std::optional<std::pair<std::string, Span>> Cursor::module_name() {
  skip_blanks();
  const std::size_t b = pos_;
  const char c = peek();
  if (!module_char(c) || rest().substr(0, 3) == "-->" || rest().substr(0, 3) == "-o>")
    return std::nullopt;
  std::size_t n = 1;
  if (c == '@' && module_char(peek(1))) {
    n = 2;
    if (takes_sub_letter(peek(1)) && alpha(peek(2))) n = 3;
  } else if ((c == '?' || c == '~') && alpha(peek(1))) {
    n = 2;
  }
  pos_ += n;
  return std::pair{line_.text.substr(b, n), span(b, b + n)};
}

std::optional<ast::Module> Cursor::module() {
  auto name = module_name();
  if (!name) return std::nullopt;
  ast::Module m{std::move(name->first), name->second, {}};
  skip_blanks();
  if (peek() != '(') return m;
  ++pos_;
  if (eat(")")) {
    error(m.span, fmt::format("'{}()': cpfg needs a parameter inside the parentheses", m.name));
    return m;
  }
  do {
    m.args.push_back(expression("a parameter"));
  } while (!failed_ && eat(","));
  if (!failed_ && !eat(")")) error(here(), "expected ',' or ')' after a parameter");
  return m;
}

std::optional<ast::Pattern> Cursor::pattern() {
  auto name = module_name();
  if (!name) return std::nullopt;
  ast::Pattern p{std::move(name->first), name->second, {}};
  skip_blanks();
  if (peek() != '(') return p;
  ++pos_;
  do {
    skip_blanks();
    const std::size_t b = pos_;
    while (word_char(peek())) ++pos_;
    if (pos_ == b || !alpha(line_.text[b])) {
      error(here(), "expected a parameter name");
      return p;
    }
    p.formals.push_back(ast::Formal{line_.text.substr(b, pos_ - b), span(b, pos_)});
  } while (eat(","));
  if (!eat(")")) error(here(), "expected ',' or ')' after a parameter name");
  return p;
}

ast::Expr Cursor::expression(std::string_view what) {
  skip_blanks();
  if (pos_ >= line_.text.size() || looking_at("-->")) {
    error(here(), fmt::format("expected {}", what));
    return number(0, here());
  }
  depth_ = 0;
  ++in_expression_;
  ast::Expr e = ternary();
  --in_expression_;
  return e;
}

ast::Expr Cursor::ternary() {
  if (nesting_ >= kMaxNesting) {
    error(here(), fmt::format("expression nested too deeply (more than {} levels)", kMaxNesting));
    return number(0, here());
  }
  ++nesting_;
  ast::Expr e = conditional();
  --nesting_;
  return e;
}

ast::Expr Cursor::conditional() {
  ast::Expr c = binary(0);
  if (failed_ || !eat("?")) return c;
  ast::Expr a = ternary();
  if (!failed_ && !eat(":")) error(here(), "expected ':' of '?:'");
  ast::Expr b = ternary();
  ast::Expr e;
  e.kind = ast::Expr::Kind::Conditional;
  e.span = c.span;
  e.args = {std::move(c), std::move(a), std::move(b)};
  return e;
}

ast::Expr Cursor::binary(int level) {
  // cpfg's levels from `||` to `* / %`; `<>` is its other spelling of `!=`.
  static constexpr std::string_view kLevels[][4] = {
      {"||"}, {"&&"}, {"==", "!=", "<>"}, {"<=", ">=", "<", ">"}, {"+", "-"}, {"*", "/", "%"}};
  if (level == static_cast<int>(std::size(kLevels))) return power();
  ast::Expr lhs = binary(level + 1);
  while (!failed_) {
    std::string_view found;
    skip_blanks();
    for (std::string_view candidate : kLevels[level]) {
      if (candidate.empty() || !looking_at(candidate)) continue;
      // An arrow ends the expression: "-->" is not minus.
      if (candidate == "-" && (rest().substr(0, 3) == "-->" || rest().substr(0, 3) == "-o>"))
        continue;
      if (candidate == "<" && peek(1) == '>') continue;
      found = candidate;
      break;
    }
    if (found.empty()) break;
    const Span at = here();
    pos_ += found.size();
    if (++depth_ > kMaxDepth) {
      error(at, fmt::format("expression too long (more than {} operators)", kMaxDepth));
      break;
    }
    ast::Expr rhs = binary(level + 1);
    lhs = op(found == "<>" ? "!=" : std::string(found), std::move(lhs), std::move(rhs), at);
  }
  return lhs;
}

// `^` is power, left-associative, and binds less tightly than unary minus: -2^2 is 4.
ast::Expr Cursor::power() {
  ast::Expr lhs = unary();
  while (!failed_ && eat("^")) {
    const Span at = span(pos_ - 1, pos_);
    if (++depth_ > kMaxDepth) {
      error(at, fmt::format("expression too long (more than {} operators)", kMaxDepth));
      break;
    }
    lhs = op("^", std::move(lhs), unary(), at);
  }
  return lhs;
}

ast::Expr Cursor::unary() {
  skip_blanks();
  const char c = peek();
  // '&' before a name is its address, for fscanf (the names pass allows it nowhere else).
  if ((c == '-' && rest().substr(0, 3) != "-->") || (c == '!' && peek(1) != '=') ||
      (c == '&' && peek(1) != '&')) {
    const Span at = here();
    ++pos_;
    if (nesting_ >= kMaxNesting) {
      error(at, fmt::format("expression nested too deeply (more than {} levels)", kMaxNesting));
      return number(0, at);
    }
    ast::Expr e;
    e.kind = ast::Expr::Kind::Unary;
    e.text.assign(1, c);
    e.span = at;
    ++nesting_;
    e.args.push_back(unary());
    --nesting_;
    return e;
  }
  return primary();
}

ast::Expr Cursor::primary() {
  skip_blanks();
  const std::size_t b = pos_;
  const char c = peek();
  if (digit(c) || (c == '.' && digit(peek(1)))) {
    while (digit(peek())) ++pos_;
    if (peek() == '.') {
      ++pos_;
      while (digit(peek())) ++pos_;
    }
    if ((peek() == 'e' || peek() == 'E') &&
        (digit(peek(1)) || ((peek(1) == '+' || peek(1) == '-') && digit(peek(2))))) {
      pos_ += 2;
      while (digit(peek())) ++pos_;
    }
    ast::Expr e =
        number(std::strtod(line_.text.substr(b, pos_ - b).c_str(), nullptr), span(b, pos_));
    e.text = line_.text.substr(b, pos_ - b);
    return e;
  }
  if (c == '(') {
    ++pos_;
    ast::Expr e = ternary();
    if (!failed_ && !eat(")")) error(here(), "expected ')'");
    return e;
  }
  if (c == '"') {
    // cpfg's strings end at the next quote on the line; \n, \t and \r are escapes, a backslash
    // before any other character gives that character.
    ast::Expr e;
    e.kind = ast::Expr::Kind::String;
    e.span = here();
    ++pos_;
    while (peek() != '"' && peek() != '\0') {
      char ch = peek();
      ++pos_;
      if (ch == '\\' && peek() != '\0') {
        const char next = peek();
        ++pos_;
        ch = next == 'n' ? '\n' : next == 't' ? '\t' : next == 'r' ? '\r' : next;
      }
      e.text += ch;
    }
    if (!eat("\"")) error(e.span, "this string has no closing '\"'");
    return e;
  }
  if (alpha(c)) {
    while (word_char(peek())) ++pos_;
    std::string name = line_.text.substr(b, pos_ - b);
    const Span at = span(b, pos_);
    if (peek() == '[') {
      ast::Expr e;
      e.kind = ast::Expr::Kind::Index;
      e.text = std::move(name);
      e.span = at;
      e.args = subscripts();
      return e;
    }
    if (peek() != '(') return ast::Expr::make_variable(std::move(name), at);
    ++pos_;
    std::vector<ast::Expr> args;
    if (!eat(")")) {
      do {
        args.push_back(ternary());
      } while (!failed_ && eat(","));
      if (!failed_ && !eat(")")) error(here(), "expected ',' or ')' after an argument");
    }
    return call(std::move(name), at, std::move(args));
  }
  error(here(), c == '\0' ? std::string("the expression ends early")
                          : fmt::format("unexpected '{}' in an expression", c));
  return number(0, here());
}

ast::Expr Cursor::call(std::string name, Span at, std::vector<ast::Expr> args) {
  for (std::string_view u : kUnsupported)
    if (name == u) {
      error(at, fmt::format("cpfg's function '{}' is not supported yet", name));
      return number(0, at);
    }
  const bool one = args.size() == 1;
  if (one && (name == "sin" || name == "cos" || name == "tan"))
    return call_of(name, {op("*", std::move(args[0]), number(kRadiansPerDegree, at), at)}, at);
  if (one && (name == "asin" || name == "acos" || name == "atan"))
    return op("*", call_of(name, std::move(args), at), number(kDegreesPerRadian, at), at);
  if (one && name == "fabs") return call_of("abs", std::move(args), at);
  // cpfg's trunc rounds: floor(x + 0.5).
  if (one && name == "trunc")
    return call_of("floor", {op("+", std::move(args[0]), number(0.5, at), at)}, at);
  if (one && name == "sign") {
    ast::Expr x = args[0];
    return op("-", op(">", std::move(x), number(0, at), at),
              op("<", std::move(args[0]), number(0, at), at), at);
  }
  // ran(a) is uniform in [0, a), nran(mean, deviation) normal: lsys's own generator draws
  // them (not cpfg's sequence).
  if (one && name == "ran") return call_of("rand", {number(0, at), std::move(args[0])}, at);
  if (args.size() == 2 && name == "nran") return call_of("nrand", std::move(args), at);
  return call_of(std::move(name), std::move(args), at);
}

std::vector<ast::Expr> Cursor::subscripts() {
  std::vector<ast::Expr> out;
  while (!failed_ && peek() == '[') {
    ++pos_;
    out.push_back(expression("a subscript"));
    if (!failed_ && !eat("]")) error(here(), "expected ']' after a subscript");
    skip_blanks();
  }
  return out;
}

std::string Cursor::word() {
  skip_blanks();
  if (!alpha(peek())) return {};
  const std::size_t b = pos_;
  while (word_char(peek())) ++pos_;
  return line_.text.substr(b, pos_ - b);
}

bool Cursor::keyword(std::string_view word) {
  skip_blanks();
  if (rest().substr(0, word.size()) != word || word_char(peek(word.size()))) return false;
  pos_ += word.size();
  return true;
}

std::vector<ast::Code> Cursor::block() {
  std::vector<ast::Code> out;
  if (!eat("{")) {
    error(here(), "expected '{'");
    return out;
  }
  if (++blocks_ > kMaxNesting) {
    error(here(), fmt::format("blocks nested too deeply (more than {} levels)", kMaxNesting));
    return out;
  }
  while (!failed_ && !eat("}")) {
    if (at_end()) {
      error(here(), "this block has no closing '}'");
      break;
    }
    if (std::optional<ast::Code> c = statement()) out.push_back(std::move(*c));
  }
  --blocks_;
  return out;
}

std::optional<ast::Code> Cursor::statement() {
  skip_blanks();
  ast::Code c;
  c.span = here();
  const auto test = [&](std::string_view what) {
    if (!eat("(")) {
      error(here(), fmt::format("expected '(' after '{}'", what));
      return;
    }
    c.value = expression("a test");
    if (!failed_ && !eat(")")) error(here(), "expected ')'");
  };
  if (keyword("if")) {
    c.kind = ast::Code::Kind::If;
    test("if");
    if (!failed_) c.body = block();
    if (!failed_ && keyword("else")) c.otherwise = block();
    return c;
  }
  if (keyword("while")) {
    c.kind = ast::Code::Kind::While;
    test("while");
    if (!failed_) c.body = block();
    return c;
  }
  if (keyword("do")) {
    c.kind = ast::Code::Kind::Do;
    c.body = block();
    if (!failed_ && !keyword("while")) error(here(), "expected 'while' after the body of 'do'");
    if (!failed_) test("while");
  } else {
    const std::size_t b = pos_;
    while (word_char(peek())) ++pos_;
    const std::size_t name_end = pos_;
    std::vector<ast::Expr> index;
    const bool named = pos_ > b && alpha(line_.text[b]);
    if (named && peek() == '[') index = subscripts();
    skip_blanks();
    const bool assignment = named && !failed_ && peek() == '=' && peek(1) != '=';
    if (assignment) {
      c.kind = ast::Code::Kind::Assign;
      c.target = line_.text.substr(b, name_end - b);
      c.target_index = std::move(index);
      ++pos_;
      c.value = expression("a value");
    } else {
      pos_ = b;
      c.kind = ast::Code::Kind::Evaluate;
      c.value = expression("a statement");
    }
  }
  if (!failed_ && !eat(";")) error(here(), "expected ';' after the statement");
  return c;
}

}  // namespace lsys::cpfg
