// The compiler's entry points: a .lsys file (and what it includes) → checked Program IR.
// The passes run in this order (src/passes.hpp lists what each needs and guarantees):
//   load (includes, cycles) → settings (defines, tables, statements) → modules (arity,
//   brackets) → names (formals, functions, variables) → probabilities → lower (IR).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lsys/compiler/ast.hpp"
#include "lsys/compiler/diagnostics.hpp"
#include "lsys/compiler/parse.hpp"
#include "lsys/ir/program.hpp"

namespace lsys {

// The library folder that ships with lsys (stdlib/), from LSYS_STDLIB or the build.
std::vector<std::string> default_library_paths();

// The language of a source: .lsys, or cpfg's .l files (read as cpfg reads them and lowered to
// the same program). Auto reads files named *.l as cpfg.
enum class Dialect : std::uint8_t { Auto, Lsys, Cpfg };
bool is_cpfg(const std::string& path, Dialect dialect);

struct CompileOptions {
  std::vector<std::pair<std::string, double>> defines;  // -D NAME=VALUE
  std::optional<std::uint32_t> derivation_length;       // -n
  std::optional<std::uint64_t> seed;                    // --seed
  // Searched by include after the including file's folder.
  std::vector<std::string> library_paths = default_library_paths();
  Dialect dialect = Dialect::Auto;
  // Read a cpfg file as cpfg's window reads it, the view file first, so that the names of a
  // function gallery are the functions' ids in the L-system (what the commands that draw do);
  // otherwise as `cpfg -g` reads it, where those names are undefined and 0.
  bool cpfg_window = false;
};

struct Compilation {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<ir::Program> program;        // set when there is no error
  std::vector<std::string> unknown_defines;  // -D names that the file does not define
  std::string unreadable;  // why the main file could not be read (exit 74); empty if it was
};

Compilation compile_file(const std::string& path, const CompileOptions& options = {});
Compilation compile_source(const std::string& name, std::string text,
                           const CompileOptions& options = {});

// One file parsed for the printer: its own statements (includes not expanded).
struct ParsedSource {
  SourceSet sources;
  Diagnostics diagnostics;
  ast::File file;
  DeclaredNames names;     // declared in the file and in what it includes
  std::string unreadable;  // as Compilation::unreadable
};
ParsedSource parse_file(const std::string& path, const CompileOptions& options = {});

// A cpfg file as .lsys text (`text`), where what it says can be said in .lsys; the errors
// name what cannot (statement blocks, variables, predecessors of several modules, ...), the
// warnings what will differ (random draws).
struct Conversion {
  SourceSet sources;
  Diagnostics diagnostics;
  std::optional<std::string> text;
  std::string unreadable;  // as Compilation::unreadable
};
Conversion convert_cpfg(const std::string& path, const CompileOptions& options = {});
ParsedSource parse_source(const std::string& name, std::string text,
                          const CompileOptions& options = {});

}  // namespace lsys
