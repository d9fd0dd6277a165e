// What the subcommands share: the Command each one is, exit statuses, error types, the option
// groups (derive, geometry) and option helpers (add_choice, up_axes) several take, compiling
// with diagnostics printed, and the checks and cleanup of output files.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "lsys/compiler/compile.hpp"
#include "lsys/core/error.hpp"
#include "lsys/core/point_cloud.hpp"
#include "lsys/derive/derive.hpp"
#include "lsys/mesh/mesh.hpp"
#include "lsys/turtle/geometry.hpp"

namespace lsys::cli {

constexpr int kOk = 0, kUsage = 2, kInvalid = 65, kInternal = 70, kIo = 74;

inline constexpr const char* kExitStatus =
    "Exit status: 0 success, 2 bad command-line usage, 65 invalid input (a .lsys error, a bad\n"
    "point cloud, a limit passed), 74 a file could not be read or written, 70 an internal error.";

// A subcommand of `lsys`: its name, its one-line help, and add_flags, which registers its
// positionals and flags on the subcommand's CLI::App (in the order --help lists them; its
// footer already holds kExitStatus, which a longer footer keeps at its end) and returns what
// runs the command once they are parsed.
struct Command {
  std::string name, help;
  std::function<std::function<int()>(CLI::App&)> add_flags;
};

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// An output the command cannot write: core's I/O error, exit status 74.
using IoError = core::IoError;

// The options of `lsys derive` that every deriving subcommand also takes.
struct DeriveArgs {
  std::optional<std::uint32_t> steps;
  std::vector<std::string> defines;
  std::optional<std::uint64_t> seed;
  unsigned threads = 0;
  std::uint64_t max_modules = 0;
  std::string dialect = "auto";
  // Where a cpfg file's fopen writes: the folder of the command's output (derive's is the
  // current folder).
  std::string output_folder = ".";

  void add_to(CLI::App& app);
  CompileOptions compile_options() const;
  derive::Options derive_options(const ir::Program& p) const;
};

// Options of the subcommands that make geometry from a .lsys file.
struct GeometryArgs {
  DeriveArgs derive;
  bool frustums = false;  // --frustums
  bool tubes = false;     // --tubes, the default, accepted for symmetry
  int tube_sides = 8;
  double width_scale = 1;
  std::uint64_t max_triangles = 0;  // 0: mesh::default_max_triangles()

  // The derive options' compile options, a cpfg file read as cpfg's window reads it.
  CompileOptions compile_options() const;
  // The same, writing a cpfg file's files beside `output`.
  GeometryArgs beside(const std::string& output) const;
};

// The derive options, then the geometry options, on `app`.
void add_geometry(CLI::App& app, GeometryArgs& g);

// The derived, interpreted string of `p` after `steps` steps, read by the turtle.
geom::Geometry geometry_of(const ir::Program& p, const GeometryArgs& g, std::uint32_t steps);
mesh::Options mesh_options(const GeometryArgs& g);
// The mesh of geometry_of().
mesh::Mesh mesh_of(const ir::Program& p, const GeometryArgs& g, std::uint32_t steps);

// An option taking one of `choices` (in any case) into an enum; anything else is an error
// that lists them.
template <class E>
CLI::Option* add_choice(CLI::App& app, const std::string& name, E& target,
                        std::vector<std::pair<std::string, E>> choices, const std::string& help) {
  std::string names;
  for (const auto& choice : choices) names += (names.empty() ? "" : "|") + choice.first;
  auto set = [&target, choices, name, names](const std::string& text) {
    for (const auto& [choice, value] : choices)
      if (CLI::detail::to_lower(text) == choice) {
        target = value;
        return;
      }
    throw CLI::ValidationError(name, fmt::format("'{}' is not one of {}", text, names));
  };
  return app.add_option_function<std::string>(name, set, help)->type_name(names);
}

// The values of --up (extract, render).
std::vector<std::pair<std::string, core::Up>> up_axes();

// Compiles `file`, printing its diagnostics; the exit status to stop with, if any.
std::optional<int> compile(const std::string& file, const CompileOptions& options,
                           Compilation& out);

// A path's extension in lower case, with its dot.
std::string lower_extension(const std::string& path);

// A path named as a point cloud: an extension core::read_cloud reads.
bool is_cloud(const std::string& path);
// The --dialect flag: auto (files named *.l are cpfg's), lsys or cpfg.
void add_dialect(CLI::App& app, std::string& dialect);
Dialect dialect_of(const std::string& flag);

// Refuses an output file, given with `option`, that would overwrite one of the inputs
// (UsageError) or whose folder does not exist or is not writable (IoError), so that a command
// fails before its work and before writing any of its outputs. An empty `output` passes.
void check_output(const std::string& option, const std::string& output,
                  const std::vector<std::string>& inputs);
// The same for an output folder, which may not exist yet if its parent does.
void check_output_folder(const std::string& option, const std::string& folder);

// The outputs of a command that writes more than one: each is written (atomically) by a call
// of write(); unless keep() is called, the destructor removes those written, so that a command
// that fails half-way leaves no output behind. A folder is removed only if write() made it.
class Outputs {
 public:
  Outputs() = default;
  Outputs(const Outputs&) = delete;
  Outputs& operator=(const Outputs&) = delete;
  ~Outputs();

  void write(const std::string& path, const std::function<void()>& write);
  void keep() { written_.clear(); }

 private:
  std::vector<std::string> written_;
};

// The examples folder (LSYS_EXAMPLES, else the source tree's).
std::string examples_dir();

// The benchmark trees in metres (bench/trees of the source tree).
std::string trees_dir();

}  // namespace lsys::cli
