// Pass "load": reads the main file and, recursively, what it includes (beside the including
// file, then in the library paths), each file once; reports missing files and include
// cycles; builds every AST with the declarations of all files; flattens the statements.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <map>

#include <fmt/format.h>

#include "cpfg/notes.hpp"
#include "cpfg/read.hpp"
#include "cpfg/view.hpp"
#include "lsys/compiler/compile.hpp"
#include "lsys/core/files.hpp"
#include "passes.hpp"

namespace lsys {

namespace fs = std::filesystem;

namespace {

// A source file's text, or why it cannot be read.
struct Text {
  std::optional<std::string> text;
  std::string error;
};

// Past this a file is not a .lsys source (and /dev/zero does not fill the memory).
constexpr std::size_t kMaxSourceBytes = std::size_t{64} << 20;

Text read_text(const std::string& path) {
  try {
    return {core::read_file(path, kMaxSourceBytes, "a .lsys source"), {}};
  } catch (const core::ReadError& e) {
    return {std::nullopt, e.reason};
  }
}

struct Loaded {
  std::size_t parsed;
  ast::File file;
};

class Loader {
 public:
  Loader(SourceSet& sources, Diagnostics& diagnostics, const CompileOptions& options)
      : sources_(sources),
        diagnostics_(diagnostics),
        options_(options),
        parser_(sources, diagnostics) {}

  // Loads `text` as the file `path` and everything it includes.
  void load_main(const std::string& path, std::string text) {
    main_ = load(path, std::move(text), {});
    for (auto& [key, unit] : units_) unit.file = parser_.build(unit.parsed, names_);
  }

  const ast::File& main_file() const { return units_.at(main_).file; }
  const DeclaredNames& names() const { return names_; }
  const DeclaredNames& failed_defines() const { return failed_defines_; }

  void flatten(std::vector<const ast::Statement*>& out) const {
    std::vector<std::string> done;
    flatten(main_, out, done);
  }

 private:
  std::string key(const std::string& path) const {
    std::error_code ec;
    fs::path p = fs::weakly_canonical(fs::absolute(path), ec);
    return ec ? path : p.string();
  }

  std::optional<std::string> resolve(const std::string& include, const std::string& from) const {
    std::vector<fs::path> candidates;
    if (fs::path(include).is_absolute()) {
      candidates.emplace_back(include);
    } else {
      candidates.push_back(fs::path(from).parent_path() / include);
      for (const std::string& dir : options_.library_paths)
        candidates.push_back(fs::path(dir) / include);
    }
    std::error_code ec;
    for (const fs::path& c : candidates)
      if (fs::is_regular_file(c, ec)) return c.string();
    return std::nullopt;
  }

  std::string load(const std::string& path, std::string text, std::vector<std::string> stack) {
    std::string k = key(path);
    stack.push_back(k);
    std::uint32_t id = sources_.add(path, std::move(text));
    std::size_t parsed = parser_.parse(id);
    units_.emplace(k, Loaded{parsed, {}});
    DeclaredNames declared = parser_.declared(parsed);
    names_.insert(declared.begin(), declared.end());
    DeclaredNames failed = parser_.failed_defines(parsed);
    failed_defines_.insert(failed.begin(), failed.end());
    for (const auto& [include, span] : parser_.includes(parsed)) {
      std::optional<std::string> found = resolve(include, path);
      if (!found) {
        diagnostics_.error(span, fmt::format("cannot find the included file '{}'", include));
        continue;
      }
      std::string ik = key(*found);
      auto cycle = std::find(stack.begin(), stack.end(), ik);
      if (cycle != stack.end()) {
        std::string chain;
        for (auto it = cycle; it != stack.end(); ++it)
          chain += fs::path(*it).filename().string() + " -> ";
        diagnostics_.error(
            span, fmt::format("include cycle: {}{}", chain, fs::path(ik).filename().string()));
        continue;
      }
      if (units_.count(ik) != 0) continue;
      Text included = read_text(*found);
      if (!included.text) {
        diagnostics_.error(
            span, fmt::format("cannot read the included file '{}': {}", *found, included.error));
        continue;
      }
      load(*found, std::move(*included.text), stack);
    }
    return k;
  }

  void flatten(const std::string& k, std::vector<const ast::Statement*>& out,
               std::vector<std::string>& done) const {
    done.push_back(k);
    for (const ast::Statement& st : units_.at(k).file.statements) {
      if (const auto* inc = std::get_if<ast::Include>(&st.body)) {
        const std::string& from = sources_.file(st.span.file).path;
        std::optional<std::string> found = resolve(inc->path, from);
        if (!found) continue;
        std::string ik = key(*found);
        if (units_.count(ik) == 0 || std::find(done.begin(), done.end(), ik) != done.end())
          continue;
        flatten(ik, out, done);
        continue;
      }
      out.push_back(&st);
    }
  }

  SourceSet& sources_;
  Diagnostics& diagnostics_;
  const CompileOptions& options_;
  Parser parser_;
  std::map<std::string, Loaded> units_;
  DeclaredNames names_, failed_defines_;
  std::string main_;
};

// A cpfg file read into the AST: the command line's defines are its preprocessor's, and those
// the file never #defines are unknown.
struct CpfgFile {
  ast::File file;
  std::vector<std::string> unknown_defines;
  cpfg::ViewData view;
};

CpfgFile read_cpfg(const std::string& path, std::string text, SourceSet& sources,
                   Diagnostics& diagnostics, const CompileOptions& options) {
  const std::uint32_t id = sources.add(path, std::move(text));
  cpfg::PreprocessOptions o{options.defines, options.library_paths, {}};
  cpfg::ViewData view = cpfg::read_companions(path, sources, diagnostics, o);
  cpfg::PreprocessOptions with_names = o;
  for (std::size_t i = 0; options.cpfg_window && i < view.gallery_names.size(); ++i) {
    const std::string& name = view.gallery_names[i];
    const bool given = std::any_of(o.defines.begin(), o.defines.end(),
                                   [&](const auto& d) { return d.first == name; });
    if (!name.empty() && !given)
      with_names.predefined.emplace_back(name, static_cast<double>(i + 1));
  }
  cpfg::Preprocessed pre = cpfg::preprocess(id, sources, diagnostics, with_names);
  CpfgFile out{cpfg::read(pre.text, diagnostics), {}, std::move(view)};
  cpfg::note_left_out(out.file, options.cpfg_window, diagnostics);
  for (const auto& [name, value] : options.defines)
    if (pre.defined.count(name) == 0) out.unknown_defines.push_back(name);
  return out;
}

Compilation compile(const std::string& path, Text text, const CompileOptions& options) {
  Compilation c;
  if (!text.text) {
    c.unreadable = text.error;
    return c;
  }
  Loader loader(c.sources, c.diagnostics, options);
  CpfgFile cpfg_file;
  CompileOptions cpfg_options = options;
  const bool cpfg = is_cpfg(path, options.dialect);
  if (cpfg) {
    cpfg_file = read_cpfg(path, std::move(*text.text), c.sources, c.diagnostics, options);
    cpfg_options.defines.clear();
  } else {
    loader.load_main(path, std::move(*text.text));
  }
  passes::Context ctx(c.diagnostics, cpfg ? cpfg_options : options);
  ctx.cpfg = cpfg;
  if (cpfg) {
    for (const ast::Statement& st : cpfg_file.file.statements) ctx.statements.push_back(&st);
    ctx.blocks = &cpfg_file.file.blocks;
    ctx.view = &cpfg_file.view;
  } else {
    loader.flatten(ctx.statements);
  }
  // After syntax errors the checks still run over the statements that parsed, so that one
  // run reports every error; what a broken statement would have defined is not missed again.
  ctx.syntax_errors = c.diagnostics.has_errors();
  ctx.unresolved = loader.failed_defines();
  passes::settings(ctx);
  c.unknown_defines = cpfg ? cpfg_file.unknown_defines : ctx.unknown_defines;
  passes::modules(ctx);
  passes::names(ctx);
  passes::probabilities(ctx);
  if (c.diagnostics.has_errors() || !c.unknown_defines.empty()) return c;
  c.program = passes::lower(ctx);
  if (cpfg) c.program->source_folder = std::filesystem::path(path).parent_path().string();
  // Lowering folds the constant parts of productions, which can still fail (a constant
  // table index out of range): then there is no program.
  if (c.diagnostics.has_errors()) c.program.reset();
  return c;
}

ParsedSource parse(const std::string& path, Text text, const CompileOptions& options) {
  ParsedSource p;
  if (!text.text) {
    p.unreadable = text.error;
    return p;
  }
  if (is_cpfg(path, options.dialect)) {
    p.file = read_cpfg(path, std::move(*text.text), p.sources, p.diagnostics, options).file;
    return p;
  }
  Loader loader(p.sources, p.diagnostics, options);
  loader.load_main(path, std::move(*text.text));
  p.file = loader.main_file();
  p.names = loader.names();
  return p;
}

}  // namespace

Compilation compile_file(const std::string& path, const CompileOptions& options) {
  return compile(path, read_text(path), options);
}

Compilation compile_source(const std::string& name, std::string text,
                           const CompileOptions& options) {
  return compile(name, Text{std::move(text), {}}, options);
}

ParsedSource parse_file(const std::string& path, const CompileOptions& options) {
  return parse(path, read_text(path), options);
}

ParsedSource parse_source(const std::string& name, std::string text,
                          const CompileOptions& options) {
  return parse(name, Text{std::move(text), {}}, options);
}

bool is_cpfg(const std::string& path, Dialect dialect) {
  if (dialect != Dialect::Auto) return dialect == Dialect::Cpfg;
  std::string e = fs::path(path).extension().string();
  return e == ".l" || e == ".L";
}

std::vector<std::string> default_library_paths() {
  std::vector<std::string> paths;
  if (const char* env = std::getenv("LSYS_STDLIB")) paths.emplace_back(env);
#ifdef LSYS_STDLIB_DIR
  paths.emplace_back(LSYS_STDLIB_DIR);
#endif
  return paths;
}

}  // namespace lsys
