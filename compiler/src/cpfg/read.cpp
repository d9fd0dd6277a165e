#include "read.hpp"

#include <fmt/format.h>

#include "cursor.hpp"

namespace lsys::cpfg {

namespace {

// A keyword at the start of a line, as cpfg's scanner spells it: the first letter of each word
// in either case, an optional single space between two words where cpfg allows one.
struct Keyword {
  std::string_view words;  // lower case, words separated by ' '
  bool space_optional;     // the space between the words may be left out
  bool colon;              // a ':' must follow (else it may)
};

constexpr Keyword kDerivationLength{"derivation length", true, true};
constexpr Keyword kMaximumDepth{"maximum depth", false, true};
constexpr Keyword kStartEach{"start each", true, true};
constexpr Keyword kEndEach{"end each", true, true};
constexpr Keyword kRing{"ring lsystem", false, false};

// The length of `k` at the start of `s`, or 0.
std::size_t keyword_length(std::string_view s, const Keyword& k) {
  std::size_t i = 0, w = 0;
  bool word_start = true;
  while (w < k.words.size()) {
    const char want = k.words[w];
    if (want == ' ') {
      if (i < s.size() && s[i] == ' ')
        ++i;
      else if (!k.space_optional)
        return 0;
      ++w;
      word_start = true;
      continue;
    }
    if (i >= s.size()) return 0;
    const char got = s[i];
    const bool same = got == want || (word_start && got == want - 'a' + 'A');
    if (!same) return 0;
    ++i;
    ++w;
    word_start = false;
  }
  if (k.colon) return i < s.size() && s[i] == ':' ? i + 1 : 0;
  if (i < s.size() && (std::isalnum(static_cast<unsigned char>(s[i])) || s[i] == '_')) return 0;
  return i;
}

std::size_t word_keyword(std::string_view s, std::string_view lower, bool colon) {
  return keyword_length(s, Keyword{lower, false, colon});
}

// endlsystem, endLsystem, Endlsystem, EndLsystem.
std::size_t end_keyword(std::string_view s) {
  if (s.size() < 10 || (s[0] != 'e' && s[0] != 'E') || s.substr(1, 2) != "nd" ||
      (s[3] != 'l' && s[3] != 'L') || s.substr(4, 6) != "system")
    return 0;
  return s.size() > 10 && (std::isalnum(static_cast<unsigned char>(s[10])) || s[10] == '_') ? 0
                                                                                            : 10;
}

class Reader {
 public:
  explicit Reader(Diagnostics& d) : d_(d) {}

  void line(const MappedText& text) {
    const std::string_view t = text.text;
    std::size_t first = 0;
    while (first < t.size() && blank(t[first])) ++first;
    if (first == t.size()) return;
    Cursor c(text, d_);
    c.advance(first);
    const Span at = c.here();
    const std::string_view s = t.substr(first);
    if (ended_) return after_end(text, s, at);
    if (!named_) {
      const std::size_t n = word_keyword(s, "lsystem", true);
      if (n == 0) {
        error_once(at, "a cpfg file starts with 'Lsystem: NAME'");
        return;
      }
      named_ = true;
      std::string name(trimmed(s.substr(n)));
      bool plain = !name.empty();
      for (char ch : name)
        plain = plain && (std::isalnum(static_cast<unsigned char>(ch)) || ch == '_');
      if (sub_) {
        sub_at_ = file_.statements.size();
        add(ast::LsystemName{name, true, false}, at);
      } else if (plain) {
        add(ast::LsystemName{name}, at);
      }
      return;
    }
    if (std::size_t n = end_keyword(s); n > 0) {
      ended_ = true;
      add(ast::EndLsystem{}, at);
      return;
    }
    if (header(c, s, at)) return;
    if (section(c, s, at)) return;
    if (!axiom_) {
      d_.error(at,
               "expected 'Axiom:' before the productions (cpfg reads the header up to the "
               "axiom)");
      return;
    }
    production(c, at);
  }

  void finish(const MappedText& text) {
    Span end;
    for (auto o = text.origin.rbegin(); o != text.origin.rend(); ++o)
      if (o->line > 0) {
        end = *o;
        break;
      }
    if (!named_) {
      error_once(end, "a cpfg file starts with 'Lsystem: NAME'");
    } else if (!axiom_) {
      d_.error(end, "the L-system has no 'Axiom:'");
    } else if (!ended_) {
      d_.error(end, "the L-system has no 'endlsystem'");
    }
  }

  ast::File file() && { return std::move(file_); }

 private:
  template <typename Body>
  void add(Body body, Span at) {
    file_.statements.push_back(ast::Statement{std::move(body), at, {}, {}});
  }

  void error_once(Span at, std::string message) {
    if (reported_start_) return;
    reported_start_ = true;
    d_.error(at, std::move(message));
  }

  // After 'endlsystem' only another L-system may follow: a sub-L-system, with settings of its
  // own (cpfg ignores its derivation length and axiom).
  void after_end(const MappedText& text, std::string_view s, Span at) {
    if (word_keyword(s, "lsystem", true) > 0) {
      named_ = axiom_ = ended_ = stochastic_ = false;
      sub_ = true;
      section_ = ast::Section::Productions;
      return line(text);
    }
    if (!reported_after_) d_.error(at, "text after 'endlsystem'");
    reported_after_ = true;
  }

  // A block of statements, which a sub-L-system cannot have: each of its instances would keep
  // variables of its own.
  bool refused_in_sub(Span at, std::string_view what) {
    if (sub_)
      d_.error(at, fmt::format("a sub-L-system's '{}' block is not supported (each '?(n)' "
                               "would keep variables of its own)",
                               what));
    return sub_;
  }

  // Header statements (before the axiom); true when the line is one.
  bool header(Cursor& c, std::string_view s, Span at) {
    if (std::size_t n = keyword_length(s, kDerivationLength); n > 0) {
      c.advance(n);
      ast::Expr e = c.expression("the derivation length");
      if (end_of_line(c)) add(ast::DerivationLength{std::move(e)}, at);
      return true;
    }
    if (std::size_t n = word_keyword(s, "seed", true); n > 0) {
      c.advance(n);
      ast::Expr e = c.expression("a seed");
      if (!end_of_line(c)) return true;
      // In the homomorphism it seeds the homomorphism's ran(); else it makes the L-system
      // stochastic.
      if (section_ != ast::Section::Interpretation) stochastic_ = true;
      add(ast::Seed{std::move(e)}, at);
      return true;
    }
    if (std::size_t n = keyword_length(s, kMaximumDepth); n > 0) {
      if (section_ == ast::Section::Productions) {
        d_.error(at, "'maximum depth:' belongs right after 'homomorphism' or 'decomposition'");
        return true;
      }
      c.advance(n);
      ast::Expr e = c.expression("a maximum depth");
      if (end_of_line(c)) add(ast::MaximumDepth{std::move(e)}, at);
      return true;
    }
    const bool consider = word_keyword(s, "consider", true) > 0;
    if (std::size_t n =
            std::max(word_keyword(s, "ignore", true), word_keyword(s, "consider", true));
        n > 0) {
      c.advance(n);
      ast::SymbolList list;
      list.consider = consider;
      while (!c.at_end()) {
        std::optional<ast::Pattern> p = c.pattern();
        if (!p || !p->formals.empty()) {
          c.error(c.here(), fmt::format("'{}' cannot be listed in '{}:'", c.peek(),
                                        consider ? "consider" : "ignore"));
          return true;
        }
        list.symbols.push_back(std::move(*p));
      }
      add(std::move(list), at);
      return true;
    }
    if (std::size_t n = word_keyword(s, "axiom", true); n > 0) {
      if (axiom_) {
        d_.error(at, "a second 'Axiom:'");
        return true;
      }
      axiom_ = true;
      c.advance(n);
      ast::Axiom a;
      while (!c.failed() && !c.at_end()) {
        std::optional<ast::Module> m = c.module();
        if (!m) {
          c.error(c.here(), fmt::format("'{}' cannot be a module of the axiom", c.peek()));
          break;
        }
        a.modules.push_back(std::move(*m));
      }
      if (!c.failed() && a.modules.empty()) c.error(at, "the axiom is empty");
      if (!c.failed()) add(std::move(a), at);
      return true;
    }
    ast::Blocks& b = file_.blocks;
    const std::pair<std::size_t, std::vector<ast::Code>*> blocks[] = {
        {keyword_length(s, kStartEach), &b.start_each},
        {keyword_length(s, kEndEach), &b.end_each},
        {word_keyword(s, "start", true), &b.start},
        {word_keyword(s, "end", true), &b.end}};
    for (const auto& [n, block] : blocks)
      if (n > 0) {
        if (refused_in_sub(at, s.substr(0, n))) return true;
        c.advance(n);
        std::vector<ast::Code> code = c.block();
        if (end_of_line(c)) *block = std::move(code);
        return true;
      }
    if (std::size_t n = word_keyword(s, "define", true); n > 0) {
      if (refused_in_sub(at, s.substr(0, n))) return true;
      c.advance(n);
      define_block(c);
      return true;
    }
    if (std::size_t n = keyword_length(s, kRing); n > 0) {
      c.advance(n);
      if (!end_of_line(c)) return true;
      if (sub_)
        std::get<ast::LsystemName>(file_.statements[sub_at_].body).ring = true;
      else
        file_.blocks.ring = true;
      return true;
    }
    return false;
  }

  // `Define: { array a[3], m[2][2] = {1, 2, 3, 4}; ... }`: the last one counts.
  void define_block(Cursor& c) {
    std::vector<ast::ArrayDecl> arrays;
    if (!c.eat("{")) c.error(c.here(), "expected '{' after 'Define:'");
    while (!c.failed() && !c.eat("}")) {
      if (c.at_end()) {
        c.error(c.here(), "this block has no closing '}'");
        break;
      }
      const Span word_at = c.here();
      if (c.keyword("external")) {
        c.error(word_at,
                "cpfg's 'external' (an enclosing L-system's variables) is not "
                "supported yet");
        break;
      }
      if (!c.keyword("array")) {
        c.error(c.here(), "'Define:' holds 'array' declarations only");
        break;
      }
      do {
        ast::ArrayDecl a;
        a.span = c.here();
        a.name = c.word();
        if (a.name.empty() || c.peek() != '[') {
          c.error(c.here(), "expected an array's name and its sizes: 'array a[3]'");
          break;
        }
        a.dimensions = c.subscripts();
        if (!c.failed() && c.eat("=")) {
          if (!c.eat("{")) c.error(c.here(), "expected '{' and the array's values");
          while (!c.failed()) {
            a.values.push_back(c.expression("a value"));
            if (!c.eat(",")) break;
          }
          if (!c.failed() && !c.eat("}")) c.error(c.here(), "expected ',' or '}'");
        }
        arrays.push_back(std::move(a));
      } while (!c.failed() && c.eat(","));
      if (!c.failed() && !c.eat(";")) c.error(c.here(), "expected ';' after the arrays");
    }
    if (end_of_line(c)) file_.blocks.arrays = std::move(arrays);
  }

  // `homomorphism` and `decomposition` lines; true when the line is one.
  bool section(Cursor& c, std::string_view s, Span at) {
    ast::Section which;
    std::size_t n = word_keyword(s, "homomorphism", false);
    if (n > 0) {
      which = ast::Section::Interpretation;
    } else if ((n = word_keyword(s, "decomposition", false)) > 0) {
      which = ast::Section::Decomposition;
    } else {
      return false;
    }
    c.advance(n);
    c.eat(":");
    if (!c.eat("no warnings")) c.eat("warnings");
    if (!c.at_end()) {
      c.error(c.here(), "expected the end of the line (or 'warnings', 'no warnings')");
      return true;
    }
    if (!axiom_) {
      d_.error(at, "expected 'Axiom:' before this section");
      return true;
    }
    if (which == ast::Section::Decomposition && section_ == ast::Section::Interpretation) {
      d_.error(at, "cpfg needs the decomposition before the homomorphism");
      return true;
    }
    section_ = which;
    add(ast::SectionStart{which}, at);
    return true;
  }

  bool end_of_line(Cursor& c) {
    if (!c.failed() && !c.at_end()) c.error(c.here(), fmt::format("unexpected '{}'", c.peek()));
    return !c.failed();
  }

  // Formal modules up to `<`, `>`, `:` or the arrow; `*` is none.
  std::vector<ast::Pattern> patterns(Cursor& c) {
    std::vector<ast::Pattern> out;
    if (c.eat("*")) return out;
    while (!c.failed()) {
      std::optional<ast::Pattern> p = c.pattern();
      if (!p) break;
      out.push_back(std::move(*p));
    }
    return out;
  }

  void production(Cursor& c, Span at) {
    ast::Production p;
    std::vector<ast::Pattern> first = patterns(c);
    std::vector<ast::Pattern> strict = first;
    if (!c.failed() && c.eat("<")) {
      p.left = std::move(first);
      strict = patterns(c);
    }
    if (!c.failed() && c.eat(">")) p.right = patterns(c);
    if (!c.failed() && c.eat(":")) {
      if (c.looking_at("{")) p.before = c.block();
      if (!c.failed() && !c.eat("*")) p.condition = c.expression("a condition");
      if (!c.failed() && c.looking_at("{")) p.after = c.block();
    }
    if (c.failed()) return;
    // cpfg's object productions ('-o>') rewrite as '-->' does: only its rayshade output
    // makes each predecessor's successor an object of its own.
    if (!c.eat("-->") && !c.eat("-o>")) {
      c.error(c.here(), c.at_end() ? std::string("expected '-->' in this production")
                                   : fmt::format("unexpected '{}' in a predecessor (expected "
                                                 "'<', '>', ':' or '-->')",
                                                 c.peek()));
      return;
    }
    if (strict.empty()) {
      c.error(at, "the production has no predecessor");
      return;
    }
    p.predecessor = std::move(strict.front());
    p.predecessor_rest.assign(std::make_move_iterator(strict.begin() + 1),
                              std::make_move_iterator(strict.end()));
    if (!c.eat("*")) {
      while (!c.failed()) {
        std::optional<ast::Module> m = c.module();
        if (!m) break;
        p.successor.push_back(std::move(*m));
      }
    }
    if (!c.failed() && c.eat(":")) {
      const Span prob_at = c.here();
      ast::Expr e = c.expression("a probability");
      if (!stochastic_ || section_ != ast::Section::Productions) {
        d_.warning(prob_at, section_ != ast::Section::Productions
                                ? "cpfg ignores probabilities in this section"
                                : "cpfg ignores a probability in an L-system without 'Seed:' "
                                  "(only 'Seed:' makes it stochastic)");
      } else {
        p.probability = std::move(e);
      }
    }
    if (!end_of_line(c)) return;
    // In a stochastic L-system cpfg gives a production without a probability the weight 1.
    if (stochastic_ && section_ == ast::Section::Productions && !p.probability)
      p.probability = ast::Expr::make_number(1, at);
    add(std::move(p), at);
  }

  Diagnostics& d_;
  ast::File file_;
  ast::Section section_ = ast::Section::Productions;
  bool named_ = false, axiom_ = false, ended_ = false, stochastic_ = false;
  bool sub_ = false;        // in a sub-L-system (an L-system after the first)
  std::size_t sub_at_ = 0;  // its LsystemName statement
  bool reported_start_ = false, reported_after_ = false;
};

}  // namespace

ast::File read(const MappedText& text, Diagnostics& diagnostics) {
  Reader reader(diagnostics);
  for (const MappedText& line : logical_lines(text)) reader.line(line);
  reader.finish(text);
  return std::move(reader).file();
}

}  // namespace lsys::cpfg
