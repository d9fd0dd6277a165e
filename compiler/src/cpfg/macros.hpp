// Macro expansion and `#if` arithmetic for the cpfg preprocessor (preprocess.hpp).
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "lsys/compiler/diagnostics.hpp"

namespace lsys::cpfg {

struct Macro {
  bool function_like = false;
  std::vector<std::string> parameters;
  std::string body;
  bool from_command_line = false;
};
using Macros = std::map<std::string, Macro, std::less<>>;

bool identifier_start(char c);
bool identifier_char(char c);
// The length of the preprocessing number (`12`, `.5`, `1e-3`, `0x1F`) at text[i].
std::size_t number_length(std::string_view text, std::size_t i);

// Expands the macros of `text`. `raw(begin, end)` receives text copied as it is,
// `expanded(text, at)` the expansion of the macro whose name starts at byte `at`. A macro's
// arguments may run past `text` only at the top level, which is the whole run of lines
// between two directives. Errors are reported at `where(at)`.
class Expander {
 public:
  Expander(const Macros& macros, Diagnostics& diagnostics) : macros_(macros), d_(diagnostics) {}

  template <typename Raw, typename Expanded, typename Where>
  void run(std::string_view text, Raw&& raw, Expanded&& expanded, Where&& where);

  // The full expansion of a string (a macro's body, an argument) with `disabled` names not
  // expanded again; reports at `at`.
  std::string expand(std::string_view text, std::vector<std::string>& disabled, Span at, int depth);

 private:
  struct Call {
    std::vector<std::string> arguments;
    std::size_t end = 0;  // one past the ')'
  };
  // The arguments of a call whose name ends at `i` (`i` is at the blanks before '('), or
  // nullopt when no '(' follows; an unterminated list is reported.
  std::optional<Call> arguments(std::string_view text, std::size_t i, const std::string& name,
                                Span at, bool& failed) const;
  std::string substitute(const Macro& m, const std::vector<std::string>& args,
                         std::vector<std::string>& disabled, Span at, int depth);
  // One macro use at text[i] (an identifier); returns the bytes consumed and the expansion,
  // or 0 when the identifier is not expanded there.
  std::size_t use(std::string_view text, std::size_t i, std::vector<std::string>& disabled, Span at,
                  int depth, std::string& out);

  // Bytes written by expansions, at every level: past the limit, nothing more is expanded.
  static constexpr std::size_t kMaxExpansionBytes = std::size_t{256} << 20;
  std::size_t produced_ = 0;
  bool exhausted_ = false;

  const Macros& macros_;
  Diagnostics& d_;
};

template <typename Raw, typename Expanded, typename Where>
void Expander::run(std::string_view text, Raw&& raw, Expanded&& expanded, Where&& where) {
  std::vector<std::string> disabled;
  std::size_t copied = 0, i = 0;
  while (i < text.size()) {
    const char c = text[i];
    if (c == '"') {
      std::size_t j = i + 1;
      while (j < text.size() && text[j] != '"' && text[j] != '\n') j += text[j] == '\\' ? 2 : 1;
      i = std::min(text.size(), j + 1);
    } else if (std::size_t n = number_length(text, i); n > 0) {
      i += n;
    } else if (identifier_start(c)) {
      std::string out;
      const std::size_t used = use(text, i, disabled, where(i), 0, out);
      if (used == 0) {
        while (i < text.size() && identifier_char(text[i])) ++i;
        continue;
      }
      raw(copied, i);
      expanded(out, i);
      i += used;
      copied = i;
    } else {
      ++i;
    }
  }
  raw(copied, text.size());
}

// The value of an `#if` line after `defined` and macros are replaced: C's integer operators,
// identifiers left over count 0. nullopt (and a diagnostic at `at`) when it is not one.
std::optional<std::int64_t> evaluate_condition(std::string_view text, Span at,
                                               Diagnostics& diagnostics);

}  // namespace lsys::cpfg
