// lsys fmt: a .lsys file → its canonical form, printed, written in place, or checked.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "lsys/compiler/printer.hpp"
#include "lsys/core/files.hpp"

namespace lsys::cli {
namespace {

struct FmtCommand {
  std::string file;
  bool in_place = false;
  bool check_only = false;
};

int run_fmt(const FmtCommand& c) {
  CompileOptions o;
  o.dialect = Dialect::Lsys;
  if (is_cpfg(c.file, Dialect::Auto))
    throw UsageError(
        fmt::format("fmt {}: fmt formats .lsys files; 'lsys convert {} -o "
                    "FILE.lsys' writes a cpfg file as .lsys",
                    c.file, c.file));
  ParsedSource parsed = parse_file(c.file, o);
  if (!parsed.unreadable.empty()) {
    std::cerr << fmt::format("lsys: cannot read '{}': {}\n", c.file, parsed.unreadable);
    return kIo;
  }
  parsed.diagnostics.render(std::cerr, parsed.sources);
  if (parsed.diagnostics.has_errors()) return kInvalid;
  std::string text = print(parsed.file, parsed.names);
  const std::string& original = parsed.sources.file(0).text;
  if (c.check_only) {
    if (text == original) return kOk;
    std::cerr << fmt::format("{}: not formatted\n", c.file);
    return 1;
  }
  if (c.in_place) {
    if (text != original) core::write_file_atomically(c.file, text);
    return kOk;
  }
  std::cout << text;
  return kOk;
}

std::function<int()> add_flags(CLI::App& app) {
  auto c = std::make_shared<FmtCommand>();
  app.add_option("file", c->file, "The .lsys file")->required();
  app.add_flag("-i,--in-place", c->in_place, "Rewrite the file instead of printing it");
  app.add_flag("--check", c->check_only,
               "Print nothing; exit 1 when the file is not in canonical form");
  return [c] { return run_fmt(*c); };
}

}  // namespace

Command make_fmt() {
  return {"fmt", "Print a .lsys file in canonical form", add_flags};
}

}  // namespace lsys::cli
