// The `lsys` command: one subcommand per entry of commands(), and the mapping of errors to exit
// statuses (0 success, 2 bad usage, 65 invalid input, 74 unreadable or unwritable file, 70
// internal).
#include <filesystem>
#include <iostream>
#include <utility>

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include "commands.hpp"
#include "lsys/core/error.hpp"

using namespace lsys::cli;

namespace {

// Parses the command line; the exit status to stop with, if any (help, version, bad usage).
std::optional<int> parse(CLI::App& app, int argc, char** argv) {
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::string what = e.what();
    if (argc > 1 && argv[1][0] != '-' && app.get_subcommands().empty()) {
      std::string names;
      for (const CLI::App* sub : app.get_subcommands({}))
        names += (names.empty() ? "" : ", ") + sub->get_name();
      what = fmt::format("unknown command '{}' (the commands: {})", argv[1], names);
    }
    std::cerr << "lsys: " << what << "\nRun 'lsys --help' for usage.\n";
    return kUsage;
  }
  return std::nullopt;
}

// Runs a parsed command, mapping what it throws to an exit status.
int run(const std::function<int()>& command) {
  try {
    return command();
  } catch (const UsageError& e) {
    std::cerr << "lsys: " << e.what() << "\n";
    return kUsage;
  } catch (const lsys::core::InputError& e) {  // derivation, turtle, mesh, render, point cloud
    std::cerr << "lsys: error: " << e.what() << "\n";
    return kInvalid;
  } catch (const lsys::core::IoError& e) {  // a file that cannot be read or written
    std::cerr << "lsys: " << e.what() << "\n";
    return kIo;
  } catch (const std::filesystem::filesystem_error& e) {  // a folder the CLI makes itself
    std::cerr << "lsys: " << e.what() << "\n";
    return kIo;
  } catch (const std::bad_alloc&) {
    std::cerr << "lsys: out of memory (lower the derivation length or --max-modules)\n";
    return kInvalid;
  } catch (const std::exception& e) {  // core::InternalError, and anything else: a bug
    std::cerr << "lsys: internal error: " << e.what() << "\n";
    return kInternal;
  } catch (...) {
    std::cerr << "lsys: internal error: an exception of an unknown type\n";
    return kInternal;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"lsys: a compiler and runtime for parametric L-systems"};
  app.footer(kExitStatus);
  app.require_subcommand(1);
  app.set_version_flag("--version", "lsys 0.1.0");

  std::vector<std::pair<CLI::App*, std::function<int()>>> subcommands;
  for (const Command& c : commands()) {
    CLI::App* sub = app.add_subcommand(c.name, c.help);
    sub->footer(kExitStatus);  // before add_flags, which may put more above it
    subcommands.emplace_back(sub, c.add_flags(*sub));
  }

  if (std::optional<int> status = parse(app, argc, argv)) return *status;
  for (const auto& [sub, command] : subcommands)
    if (*sub) return run(command);
  return kUsage;
}
