// lsys check: .lsys files → their diagnostics only.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"

namespace lsys::cli {
namespace {

int run_check(const std::vector<std::string>& files) {
  int status = kOk;
  for (const std::string& f : files) {
    CompileOptions o;
    Compilation c = compile_file(f, o);
    if (!c.unreadable.empty()) {
      std::cerr << fmt::format("lsys: cannot read '{}': {}\n", f, c.unreadable);
      status = std::max(status, kIo);
      continue;
    }
    c.diagnostics.render(std::cerr, c.sources);
    if (c.diagnostics.has_errors() && status == kOk) status = kInvalid;
  }
  return status;
}

std::function<int()> add_flags(CLI::App& app) {
  auto files = std::make_shared<std::vector<std::string>>();
  app.add_option("files", *files, "The .lsys files")->required();
  return [files] { return run_check(*files); };
}

}  // namespace

Command make_check() {
  return {"check", "Check .lsys files and print diagnostics only", add_flags};
}

}  // namespace lsys::cli
