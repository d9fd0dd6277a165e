#include "macros.hpp"

#include <algorithm>
#include <cctype>
#include <limits>

#include <fmt/format.h>

namespace lsys::cpfg {

namespace {

// Past this, a macro expands into itself through others (or is absurd).
constexpr int kMaxExpansionDepth = 200;

bool blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f';
}

std::string trimmed(std::string_view s) {
  std::size_t b = 0, e = s.size();
  while (b < e && blank(s[b])) ++b;
  while (e > b && blank(s[e - 1])) --e;
  return std::string(s.substr(b, e - b));
}

// Newlines inside a macro's arguments become blanks, as in C.
std::string one_line(std::string s) {
  std::replace(s.begin(), s.end(), '\n', ' ');
  return s;
}

std::string stringized(std::string_view arg) {
  std::string out = "\"";
  for (char c : trimmed(arg)) {
    if (c == '"' || c == '\\') out += '\\';
    out += c;
  }
  return out + "\"";
}

}  // namespace

bool identifier_start(char c) {
  return std::isalpha(static_cast<unsigned char>(c)) || c == '_';
}
bool identifier_char(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
}

std::size_t number_length(std::string_view text, std::size_t i) {
  const auto digit = [&](std::size_t k) {
    return k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]));
  };
  if (!digit(i) && !(text[i] == '.' && digit(i + 1))) return 0;
  std::size_t j = i + 1;
  while (j < text.size()) {
    const char c = text[j];
    if ((c == '+' || c == '-') && (text[j - 1] == 'e' || text[j - 1] == 'E')) {
      ++j;
    } else if (identifier_char(c) || c == '.') {
      ++j;
    } else {
      break;
    }
  }
  return j - i;
}

std::optional<Expander::Call> Expander::arguments(std::string_view text, std::size_t i,
                                                  const std::string& name, Span at,
                                                  bool& failed) const {
  while (i < text.size() && blank(text[i])) ++i;
  if (i >= text.size() || text[i] != '(') return std::nullopt;
  Call call;
  int depth = 0;
  std::string current;
  for (std::size_t j = i + 1; j < text.size(); ++j) {
    const char c = text[j];
    if (c == '"') {
      std::size_t k = j + 1;
      while (k < text.size() && text[k] != '"' && text[k] != '\n') k += text[k] == '\\' ? 2 : 1;
      current.append(text.substr(j, std::min(text.size(), k + 1) - j));
      j = std::min(text.size() - 1, k);
      continue;
    }
    if (c == '(') ++depth;
    if (c == ')' && depth-- == 0) {
      call.arguments.push_back(one_line(std::move(current)));
      call.end = j + 1;
      return call;
    }
    if (c == ',' && depth == 0) {
      call.arguments.push_back(one_line(std::move(current)));
      current.clear();
      continue;
    }
    current += c;
  }
  d_.error(at, fmt::format("the arguments of macro '{}' have no closing ')'", name));
  failed = true;
  return std::nullopt;
}

std::string Expander::substitute(const Macro& m, const std::vector<std::string>& args,
                                 std::vector<std::string>& disabled, Span at, int depth) {
  const auto parameter = [&](std::string_view word) -> int {
    for (std::size_t p = 0; p < m.parameters.size(); ++p)
      if (m.parameters[p] == word) return static_cast<int>(p);
    return -1;
  };
  const std::string_view body = m.body;
  std::string out;
  // Whether the last piece written is the left operand of '##' (then it is taken raw).
  bool pasting = false;
  for (std::size_t i = 0; i < body.size();) {
    if (body.compare(i, 2, "##") == 0) {
      while (!out.empty() && blank(out.back())) out.pop_back();
      i += 2;
      while (i < body.size() && blank(body[i])) ++i;
      pasting = true;
      continue;
    }
    if (body[i] == '#') {
      std::size_t j = i + 1;
      while (j < body.size() && blank(body[j])) ++j;
      std::size_t k = j;
      while (k < body.size() && identifier_char(body[k])) ++k;
      if (const int p = k > j ? parameter(body.substr(j, k - j)) : -1; p >= 0) {
        out += stringized(args[p]);
        i = k;
        pasting = false;
        continue;
      }
    }
    if (std::size_t n = number_length(body, i); n > 0) {
      out.append(body.substr(i, n));
      i += n;
      pasting = false;
      continue;
    }
    if (identifier_start(body[i])) {
      std::size_t k = i;
      while (k < body.size() && identifier_char(body[k])) ++k;
      const std::string_view word = body.substr(i, k - i);
      const int p = parameter(word);
      if (p < 0) {
        out.append(word);
      } else {
        std::size_t after = k;
        while (after < body.size() && blank(body[after])) ++after;
        const bool pasted = pasting || body.compare(after, 2, "##") == 0;
        out += pasted ? trimmed(args[p]) : expand(args[p], disabled, at, depth + 1);
      }
      i = k;
      pasting = false;
      continue;
    }
    out += body[i++];
    pasting = false;
  }
  return out;
}

std::size_t Expander::use(std::string_view text, std::size_t i, std::vector<std::string>& disabled,
                          Span at, int depth, std::string& out) {
  if (exhausted_) return 0;
  std::size_t k = i;
  while (k < text.size() && identifier_char(text[k])) ++k;
  const std::string name(text.substr(i, k - i));
  const auto found = macros_.find(name);
  if (found == macros_.end() || std::count(disabled.begin(), disabled.end(), name) > 0) return 0;
  if (depth > kMaxExpansionDepth) {
    d_.error(at,
             fmt::format("macro '{}' expands more than {} levels deep", name, kMaxExpansionDepth));
    return 0;
  }
  const Macro& m = found->second;
  std::size_t end = k;
  std::string body;
  if (m.function_like) {
    bool failed = false;
    std::optional<Call> call = arguments(text, k, name, at, failed);
    if (!call) return failed ? text.size() - i : 0;
    std::vector<std::string>& args = call->arguments;
    if (m.parameters.empty() && args.size() == 1 && trimmed(args[0]).empty()) args.clear();
    if (args.size() != m.parameters.size()) {
      d_.error(at,
               fmt::format("macro '{}' takes {} argument{}, given {}", name, m.parameters.size(),
                           m.parameters.size() == 1 ? "" : "s", args.size()));
      return call->end - i;
    }
    body = substitute(m, args, disabled, at, depth);
    end = call->end;
  } else {
    body = m.body;
  }
  disabled.push_back(name);
  out = expand(body, disabled, at, depth + 1);
  disabled.pop_back();
  return end - i;
}

std::string Expander::expand(std::string_view text, std::vector<std::string>& disabled, Span at,
                             int depth) {
  std::string out;
  std::size_t i = 0;
  while (i < text.size()) {
    const char c = text[i];
    std::size_t n = number_length(text, i);
    if (n == 0 && c == '"') {
      std::size_t j = i + 1;
      while (j < text.size() && text[j] != '"') j += text[j] == '\\' ? 2 : 1;
      n = std::min(text.size(), j + 1) - i;
    }
    if (n > 0) {
      out.append(text.substr(i, n));
      i += n;
      continue;
    }
    if (identifier_start(c)) {
      std::string piece;
      if (std::size_t used = use(text, i, disabled, at, depth, piece); used > 0) {
        produced_ += piece.size();
        if (produced_ > kMaxExpansionBytes) {
          if (!exhausted_)
            d_.error(at, fmt::format("macros expand to more than {} MiB here (do they double "
                                     "at every level?)",
                                     kMaxExpansionBytes >> 20));
          exhausted_ = true;
          return out;
        }
        out += piece;
        i += used;
        continue;
      }
      while (i < text.size() && identifier_char(text[i])) out += text[i++];
      continue;
    }
    out += text[i++];
  }
  return out;
}

namespace {

// Recursive descent over C's integer operators, lowest precedence first.
class Condition {
 public:
  Condition(std::string_view text, Span at, Diagnostics& d) : s_(text), at_(at), d_(d) {}

  std::optional<std::int64_t> run() {
    std::int64_t v = ternary();
    skip();
    if (!error_.empty() || i_ < s_.size()) {
      d_.error(at_, error_.empty() ? fmt::format("#if: unexpected '{}'", s_.substr(i_)) : error_);
      return std::nullopt;
    }
    return v;
  }

 private:
  void skip() {
    while (i_ < s_.size() && blank(s_[i_])) ++i_;
  }
  bool eat(std::string_view op) {
    skip();
    if (s_.compare(i_, op.size(), op) != 0) return false;
    // "<" is not the start of "<<" or "<=", "&" not of "&&", and so on.
    if (op.size() == 1 && i_ + 1 < s_.size()) {
      const char next = s_[i_ + 1];
      if ((op == "<" || op == ">") && (next == op[0] || next == '=')) return false;
      if ((op == "&" || op == "|") && next == op[0]) return false;
      if ((op == "!" || op == "=") && next == '=') return false;
    }
    i_ += op.size();
    return true;
  }
  void fail(std::string message) {
    if (error_.empty()) error_ = std::move(message);
  }

  std::int64_t ternary() {
    std::int64_t c = binary(0);
    if (!eat("?")) return c;
    std::int64_t a = ternary();
    if (!eat(":")) fail("#if: '?' without ':'");
    std::int64_t b = ternary();
    return c != 0 ? a : b;
  }

  std::int64_t binary(int level) {
    static constexpr std::string_view kLevels[][4] = {{"||"},
                                                      {"&&"},
                                                      {"|"},
                                                      {"^"},
                                                      {"&"},
                                                      {"==", "!="},
                                                      {"<=", ">=", "<", ">"},
                                                      {"<<", ">>"},
                                                      {"+", "-"},
                                                      {"*", "/", "%"}};
    if (level == static_cast<int>(std::size(kLevels))) return unary();
    std::int64_t lhs = binary(level + 1);
    for (;;) {
      std::string_view op;
      for (std::string_view candidate : kLevels[level])
        if (!candidate.empty() && eat(candidate)) {
          op = candidate;
          break;
        }
      if (op.empty()) return lhs;
      const std::int64_t rhs = binary(level + 1);
      lhs = apply(op, lhs, rhs);
    }
  }

  std::int64_t apply(std::string_view op, std::int64_t a, std::int64_t b) {
    const auto u = [](std::int64_t v) { return static_cast<std::uint64_t>(v); };
    if (op == "||") return (a != 0 || b != 0) ? 1 : 0;
    if (op == "&&") return (a != 0 && b != 0) ? 1 : 0;
    if (op == "|") return a | b;
    if (op == "^") return a ^ b;
    if (op == "&") return a & b;
    if (op == "==") return a == b ? 1 : 0;
    if (op == "!=") return a != b ? 1 : 0;
    if (op == "<=") return a <= b ? 1 : 0;
    if (op == ">=") return a >= b ? 1 : 0;
    if (op == "<") return a < b ? 1 : 0;
    if (op == ">") return a > b ? 1 : 0;
    if (op == "<<") return static_cast<std::int64_t>(u(a) << (u(b) & 63));
    if (op == ">>") return a >> (u(b) & 63);
    if (op == "+") return static_cast<std::int64_t>(u(a) + u(b));
    if (op == "-") return static_cast<std::int64_t>(u(a) - u(b));
    if (op == "*") return static_cast<std::int64_t>(u(a) * u(b));
    if (b == 0 || (a == std::numeric_limits<std::int64_t>::min() && b == -1)) {
      fail("#if: division by zero");
      return 0;
    }
    return op == "/" ? a / b : a % b;
  }

  // Nesting (of parentheses and unary operators) is bounded, so that the recursion is.
  std::int64_t unary() {
    if (depth_ >= kMaxDepth) {
      fail("#if: the expression is nested too deeply");
      i_ = s_.size();
      return 0;
    }
    ++depth_;
    const std::int64_t v = operand();
    --depth_;
    return v;
  }

  std::int64_t operand() {
    if (eat("!")) return unary() == 0 ? 1 : 0;
    if (eat("-")) return static_cast<std::int64_t>(0 - static_cast<std::uint64_t>(unary()));
    if (eat("+")) return unary();
    if (eat("~")) return ~unary();
    if (eat("(")) {
      std::int64_t v = ternary();
      if (!eat(")")) fail("#if: '(' without ')'");
      return v;
    }
    skip();
    if (std::size_t n = i_ < s_.size() ? number_length(s_, i_) : 0; n > 0) {
      std::string digits(s_.substr(i_, n));
      i_ += n;
      while (!digits.empty() && (digits.back() == 'u' || digits.back() == 'U' ||
                                 digits.back() == 'l' || digits.back() == 'L'))
        digits.pop_back();
      if (digits.find_first_of(".eEpP") != std::string::npos && digits.compare(0, 2, "0x") != 0 &&
          digits.compare(0, 2, "0X") != 0) {
        fail(fmt::format("#if: '{}' is not an integer (only integers can be tested)", digits));
        return 0;
      }
      std::size_t used = 0;
      std::int64_t v = 0;
      try {
        v = static_cast<std::int64_t>(std::stoull(digits, &used, 0));
      } catch (const std::exception&) {
        used = 0;
      }
      if (used != digits.size()) fail(fmt::format("#if: '{}' is not a number", digits));
      return v;
    }
    if (i_ < s_.size() && identifier_start(s_[i_])) {
      while (i_ < s_.size() && identifier_char(s_[i_])) ++i_;
      return 0;
    }
    fail(i_ < s_.size() ? fmt::format("#if: unexpected '{}'", s_.substr(i_))
                        : std::string("#if: the expression ends early"));
    return 0;
  }

  static constexpr int kMaxDepth = 1000;
  std::string_view s_;
  std::size_t i_ = 0;
  int depth_ = 0;
  Span at_;
  Diagnostics& d_;
  std::string error_;
};

}  // namespace

std::optional<std::int64_t> evaluate_condition(std::string_view text, Span at,
                                               Diagnostics& diagnostics) {
  return Condition(text, at, diagnostics).run();
}

}  // namespace lsys::cpfg
