// lsys derive, check, fmt.
#include <iostream>

#include <fmt/format.h>

#include "commands.hpp"
#include "lsys/compiler/printer.hpp"
#include "lsys/core/files.hpp"

namespace lsys::cli {

int run_derive(const DeriveCommand& c) {
  Compilation comp;
  if (auto status = compile(c.file, c.derive.compile_options(), comp)) return *status;
  const ir::Program& p = *comp.program;
  derive::Options o = c.derive.derive_options(p);
  derive::Result r = derive::derive(p, o);
  if (c.stats) {
    std::cout << fmt::format(
        "{{\"modules\":{},\"steps\":{},\"seconds\":{:.6f},\"peak_bytes\":{}}}\n", r.stats.modules,
        r.stats.steps, r.stats.seconds, r.stats.peak_bytes);
    return kOk;
  }
  std::optional<derive::String> interpreted;
  if (c.interpret) interpreted = derive::interpret(p, r.string, o);
  const derive::String& shown = interpreted ? *interpreted : r.string;
  if (c.format == "json")
    derive::write_json(std::cout, p, shown);
  else
    derive::write_text(std::cout, p, shown);
  std::cout.flush();
  if (!std::cout) throw IoError("cannot write the output");
  return kOk;
}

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

int run_fmt(const std::string& file, bool in_place, bool check_only) {
  CompileOptions o;
  ParsedSource parsed = parse_file(file, o);
  if (!parsed.unreadable.empty()) {
    std::cerr << fmt::format("lsys: cannot read '{}': {}\n", file, parsed.unreadable);
    return kIo;
  }
  parsed.diagnostics.render(std::cerr, parsed.sources);
  if (parsed.diagnostics.has_errors()) return kInvalid;
  std::string text = print(parsed.file, parsed.names);
  const std::string& original = parsed.sources.file(0).text;
  if (check_only) {
    if (text == original) return kOk;
    std::cerr << fmt::format("{}: not formatted\n", file);
    return 1;
  }
  if (in_place) {
    if (text != original) core::write_file_atomically(file, text);
    return kOk;
  }
  std::cout << text;
  return kOk;
}

}  // namespace lsys::cli
