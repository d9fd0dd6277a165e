// What the subcommands share: exit statuses, error types, the derive options every
// subcommand that derives takes, and compiling with diagnostics printed.
#pragma once

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "lsys/compiler/compile.hpp"
#include "lsys/derive/derive.hpp"

namespace lsys::cli {

constexpr int kOk = 0, kUsage = 2, kInvalid = 65, kInternal = 70, kIo = 74;

inline constexpr const char* kExitStatus =
    "Exit status: 0 success, 2 bad command-line usage, 65 invalid input (a .lsys error, a bad\n"
    "point cloud, a limit passed), 74 a file could not be read or written, 70 an internal error.";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};
struct IoError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// The options of `lsys derive` that every deriving subcommand also takes.
struct DeriveArgs {
  std::optional<std::uint32_t> steps;
  std::vector<std::string> defines;
  std::optional<std::uint64_t> seed;
  unsigned threads = 0;
  std::uint64_t max_modules = 0;

  void add_to(CLI::App& app);
  CompileOptions compile_options() const;
  derive::Options derive_options(const ir::Program& p) const;
};

// Compiles `file`, printing its diagnostics; the exit status to stop with, if any.
std::optional<int> compile(const std::string& file, const CompileOptions& options,
                           Compilation& out);

// A path's extension in lower case, with its dot.
std::string lower_extension(const std::string& path);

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
