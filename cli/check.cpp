// lsys check: .lsys files → their diagnostics only.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"

namespace lsys::cli {
namespace {

int run_check(const std::vector<std::string>& files, const std::string& dialect) {
  int status = kOk;
  for (const std::string& f : files) {
    CompileOptions o;
    o.dialect = dialect_of(dialect);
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
  auto dialect = std::make_shared<std::string>("auto");
  app.add_option("files", *files, "The .lsys files (or cpfg's .l files)")->required();
  add_dialect(app, *dialect);
  return [files, dialect] { return run_check(*files, *dialect); };
}

}  // namespace

Command make_check() {
  return {"check", "Check .lsys (or cpfg .l) files and print diagnostics only", add_flags};
}

}  // namespace lsys::cli
