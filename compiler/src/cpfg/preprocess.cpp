#include "preprocess.hpp"

#include <filesystem>
#include <optional>

#include <fmt/format.h>

#include "lsys/core/files.hpp"
#include "macros.hpp"

namespace lsys::cpfg {

namespace fs = std::filesystem;

namespace {

// As cpp's own limit on nested includes (a file that includes itself stops here).
constexpr int kMaxIncludeDepth = 64;
constexpr std::size_t kMaxSourceBytes = std::size_t{64} << 20;

bool blank(char c) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v';
}

// A file's lines with splices joined and comments blanked: every comment becomes one blank,
// a comment over several lines keeps its line breaks so that lines keep their numbers.
std::vector<MappedText> physical_lines(std::uint32_t file, const std::string& text,
                                       Diagnostics& d) {
  std::vector<MappedText> lines(1);
  std::uint32_t line = 1, column = 1;
  enum class In { Code, String, Block } in = In::Code;
  Span comment_start;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    const Span at{file, line, column, 1};
    const auto advance = [&](std::size_t bytes) {
      i += bytes - 1;
      column += static_cast<std::uint32_t>(bytes);
    };
    if (c == '\\' && (text.compare(i + 1, 1, "\n") == 0 || text.compare(i + 1, 2, "\r\n") == 0)) {
      i += text[i + 1] == '\r' ? 2 : 1;
      ++line;
      column = 1;
      continue;
    }
    if (c == '\n') {
      if (in == In::String) in = In::Code;
      if (in == In::Block) lines.back().append(' ', at);
      lines.emplace_back();
      ++line;
      column = 1;
      continue;
    }
    if (in == In::Block) {
      if (c == '*' && text.compare(i + 1, 1, "/") == 0) {
        in = In::Code;
        advance(2);
      } else {
        ++column;
      }
      continue;
    }
    if (in == In::Code && c == '/' && text.compare(i + 1, 1, "*") == 0) {
      in = In::Block;
      comment_start = at;
      lines.back().append(' ', at);
      advance(2);
      continue;
    }
    if (in == In::Code && c == '/' && text.compare(i + 1, 1, "/") == 0) {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
      continue;
    }
    if (c == '"') in = in == In::String ? In::Code : (in == In::Code ? In::String : in);
    if (in == In::String && c == '\\' && i + 1 < text.size() && text[i + 1] != '\n') {
      lines.back().append(c, at);
      lines.back().append(text[i + 1], Span{file, line, column + 1, 1});
      advance(2);
      continue;
    }
    lines.back().append(c, at);
    ++column;
  }
  if (in == In::Block) d.error(comment_start, "this comment has no closing '*/'");
  return lines;
}

std::string_view rest(const MappedText& line, std::size_t i) {
  return std::string_view(line.text).substr(std::min(i, line.text.size()));
}

class Preprocessor {
 public:
  Preprocessor(SourceSet& sources, Diagnostics& d, const PreprocessOptions& options)
      : sources_(sources), d_(d), options_(options) {
    for (const auto& [name, value] : options.predefined)
      macros_[name] = Macro{false, {}, fmt::format("{}", value), false};
    for (const auto& [name, value] : options.defines)
      macros_[name] = Macro{false, {}, fmt::format("{}", value), true};
  }

  void file(std::uint32_t id, int depth) {
    std::vector<MappedText> lines = physical_lines(id, sources_.file(id).text, d_);
    const std::size_t conditions = stack_.size();
    MappedText run;  // text lines since the last directive
    for (const MappedText& line : lines) {
      std::size_t i = 0;
      while (i < line.text.size() && blank(line.text[i])) ++i;
      std::size_t name_at = i + 1;
      while (name_at < line.text.size() && blank(line.text[name_at])) ++name_at;
      const bool directive = i < line.text.size() && line.text[i] == '#' &&
                             (name_at == line.text.size() || identifier_start(line.text[name_at]));
      if (!directive) {
        if (active()) {
          run.text += line.text;
          run.origin.insert(run.origin.end(), line.origin.begin(), line.origin.end());
        }
        run.append('\n', end_of(line, id));
        continue;
      }
      flush(run);
      std::size_t name_end = name_at;
      while (name_end < line.text.size() && identifier_char(line.text[name_end])) ++name_end;
      directive_line(line, line.text.substr(name_at, name_end - name_at), name_end, id, depth);
      out_.append('\n', end_of(line, id));
    }
    flush(run);
    while (stack_.size() > conditions) {
      d_.error(stack_.back().at, "this conditional has no '#endif'");
      stack_.pop_back();
    }
  }

  Preprocessed result() && { return Preprocessed{std::move(out_), std::move(defined_)}; }

 private:
  struct Conditional {
    bool active;  // the lines under it are read
    bool taken;   // a branch of it was taken
    bool saw_else;
    bool outer;  // the lines around it are read
    Span at;
  };

  bool active() const { return stack_.empty() || stack_.back().active; }

  static Span end_of(const MappedText& line, std::uint32_t id) {
    if (line.origin.empty()) return Span{id, 0, 1, 1};
    Span s = line.origin.back();
    ++s.column;
    return s;
  }

  void flush(MappedText& run) {
    if (run.text.empty()) return;
    Expander expander(macros_, d_);
    expander.run(
        run.text,
        [&](std::size_t b, std::size_t e) {
          out_.text.append(run.text, b, e - b);
          out_.origin.insert(out_.origin.end(), run.origin.begin() + b, run.origin.begin() + e);
        },
        [&](const std::string& text, std::size_t at) {
          for (char c : text) out_.append(c == '\n' ? ' ' : c, run.origin[at]);
        },
        [&](std::size_t at) { return run.origin[at]; });
    run = MappedText{};
  }

  void directive_line(const MappedText& line, const std::string& name, std::size_t after,
                      std::uint32_t id, int depth) {
    const Span at = line.origin.empty() ? Span{id, 0, 1, 1} : line.origin[line.text.find('#')];
    const std::string_view args = rest(line, after);
    if (name == "if" || name == "ifdef" || name == "ifndef") {
      const bool outer = active();
      bool value = false;
      if (outer) value = test(name, args, at);
      stack_.push_back(Conditional{outer && value, value, false, outer, at});
      return;
    }
    if (name == "elif" || name == "else" || name == "endif") {
      if (stack_.empty()) {
        d_.error(at, fmt::format("#{} without #if", name));
        return;
      }
      Conditional& c = stack_.back();
      if (name == "endif") {
        stack_.pop_back();
        return;
      }
      if (c.saw_else) {
        d_.error(at, fmt::format("#{} after #else", name));
        return;
      }
      const bool value = !c.taken && c.outer && (name == "else" || test("if", args, at));
      c.saw_else = name == "else";
      c.active = value;
      c.taken = c.taken || value;
      return;
    }
    if (!active()) return;
    if (name == "define") return define(args, at);
    if (name == "undef") {
      const std::string word = first_word(args);
      const auto m = macros_.find(word);
      if (m != macros_.end() && !m->second.from_command_line) macros_.erase(m);
      return;
    }
    if (name == "include") return include(args, at, id, depth);
    if (name == "error") {
      d_.error(at, fmt::format("#error{}", std::string(args)));
      return;
    }
    if (name.empty() || name == "pragma" || name == "line" || name == "ident") return;
    d_.error(at, fmt::format("unknown preprocessor directive '#{}'", name));
  }

  static std::string first_word(std::string_view s) {
    std::size_t b = 0;
    while (b < s.size() && blank(s[b])) ++b;
    std::size_t e = b;
    while (e < s.size() && identifier_char(s[e])) ++e;
    return std::string(s.substr(b, e - b));
  }

  bool test(const std::string& kind, std::string_view args, Span at) {
    if (kind != "if") {
      const std::string word = first_word(args);
      if (word.empty()) {
        d_.error(at, fmt::format("#{} needs a macro name", kind));
        return false;
      }
      return (macros_.count(word) != 0) == (kind == "ifdef");
    }
    // `defined NAME` and `defined(NAME)` are answered before macros are expanded.
    std::string text;
    for (std::size_t i = 0; i < args.size();) {
      if (identifier_start(args[i])) {
        std::size_t e = i;
        while (e < args.size() && identifier_char(args[e])) ++e;
        if (args.substr(i, e - i) != "defined") {
          text.append(args.substr(i, e - i));
          i = e;
          continue;
        }
        std::size_t k = e;
        while (k < args.size() && blank(args[k])) ++k;
        const bool paren = k < args.size() && args[k] == '(';
        const std::string word = first_word(args.substr(paren ? k + 1 : k));
        std::size_t next = args.find(word, k) + word.size();
        if (paren) next = args.find(')', next);
        if (word.empty() || next == std::string_view::npos) {
          d_.error(at, "#if: 'defined' needs a macro name");
          return false;
        }
        text += macros_.count(word) != 0 ? " 1 " : " 0 ";
        i = next + (paren ? 1 : 0);
        continue;
      }
      text += args[i++];
    }
    std::vector<std::string> disabled;
    const std::string expanded = Expander(macros_, d_).expand(text, disabled, at, 0);
    const std::optional<std::int64_t> v = evaluate_condition(expanded, at, d_);
    return v && *v != 0;
  }

  void define(std::string_view args, Span at) {
    std::size_t i = 0;
    while (i < args.size() && blank(args[i])) ++i;
    std::size_t e = i;
    while (e < args.size() && identifier_char(args[e])) ++e;
    if (e == i || !identifier_start(args[i])) {
      d_.error(at, "#define needs a macro name");
      return;
    }
    const std::string name(args.substr(i, e - i));
    Macro m;
    if (e < args.size() && args[e] == '(') {
      m.function_like = true;
      const std::size_t close = args.find(')', e);
      if (close == std::string_view::npos) {
        d_.error(at, fmt::format("the parameters of macro '{}' have no closing ')'", name));
        return;
      }
      std::string_view list = args.substr(e + 1, close - e - 1);
      while (!list.empty()) {
        const std::size_t comma = list.find(',');
        const std::string word = first_word(list.substr(0, comma));
        if (word.empty()) {
          d_.error(at, fmt::format("macro '{}' has an empty or bad parameter name", name));
          return;
        }
        m.parameters.push_back(word);
        if (comma == std::string_view::npos) break;
        list.remove_prefix(comma + 1);
      }
      e = close + 1;
    }
    std::string_view body = args.substr(e);
    while (!body.empty() && blank(body.front())) body.remove_prefix(1);
    while (!body.empty() && blank(body.back())) body.remove_suffix(1);
    m.body = std::string(body);
    defined_.insert(name);
    const auto old = macros_.find(name);
    if (old != macros_.end() && old->second.from_command_line) return;
    macros_[name] = std::move(m);
  }

  void include(std::string_view args, Span at, std::uint32_t id, int depth) {
    std::size_t b = 0;
    while (b < args.size() && blank(args[b])) ++b;
    const char open = b < args.size() ? args[b] : '\0';
    const char close = open == '<' ? '>' : '"';
    const std::size_t e = args.find(close, b + 1);
    if ((open != '"' && open != '<') || e == std::string_view::npos) {
      d_.error(at, "#include needs a file name in \"...\" or <...>");
      return;
    }
    const std::string name(args.substr(b + 1, e - b - 1));
    if (depth >= kMaxIncludeDepth) {
      d_.error(at, fmt::format("#include \"{}\": includes nest more than {} deep (does a file "
                               "include itself?)",
                               name, kMaxIncludeDepth));
      return;
    }
    std::vector<fs::path> candidates{fs::path(sources_.file(id).path).parent_path() / name};
    for (const std::string& dir : options_.include_paths)
      candidates.push_back(fs::path(dir) / name);
    std::error_code ec;
    for (const fs::path& c : candidates) {
      if (!fs::is_regular_file(c, ec)) continue;
      std::string text;
      try {
        text = core::read_file(c.string(), kMaxSourceBytes, "a cpfg source");
      } catch (const core::ReadError& error) {
        d_.error(at,
                 fmt::format("cannot read the included file '{}': {}", c.string(), error.reason));
        return;
      }
      file(sources_.add(c.string(), std::move(text)), depth + 1);
      return;
    }
    d_.error(at, fmt::format("cannot find the included file '{}'", name));
  }

  SourceSet& sources_;
  Diagnostics& d_;
  const PreprocessOptions& options_;
  Macros macros_;
  std::vector<Conditional> stack_;
  MappedText out_;
  std::set<std::string, std::less<>> defined_;
};

}  // namespace

Preprocessed preprocess(std::uint32_t file, SourceSet& sources, Diagnostics& diagnostics,
                        const PreprocessOptions& options) {
  Preprocessor p(sources, diagnostics, options);
  p.file(file, 0);
  return std::move(p).result();
}

}  // namespace lsys::cpfg
