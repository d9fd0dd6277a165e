// lsys derive: a .lsys file → the derived string (its query modules answered), as text or
// JSON, or its statistics.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "lsys/grow/grow.hpp"

namespace lsys::cli {
namespace {

struct DeriveCommand {
  std::string file;
  DeriveArgs derive;
  std::string format = "text";
  bool stats = false;
  bool interpret = false;
};

int run_derive(const DeriveCommand& c) {
  Compilation comp;
  if (auto status = compile(c.file, c.derive.compile_options(), comp)) return *status;
  const ir::Program& p = *comp.program;
  grow::Options g;
  g.derive = c.derive.derive_options(p);
  const derive::Options& o = g.derive;
  derive::Result r = grow::derive(p, g);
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

std::function<int()> add_flags(CLI::App& app) {
  auto c = std::make_shared<DeriveCommand>();
  app.add_option("file", c->file, "The .lsys file (or cpfg's .l file)")->required();
  c->derive.add_to(app);
  app.add_option("--format", c->format, "Output format")->check(CLI::IsMember({"text", "json"}));
  app.add_flag("--stats", c->stats,
               "Print one JSON line {modules, steps, seconds, peak_bytes} instead of the string");
  app.add_flag("--interpret", c->interpret,
               "Apply the interpretation rules to the derived string before printing it");
  return [c] { return run_derive(*c); };
}

}  // namespace

Command make_derive() {
  return {"derive", "Derive a .lsys file and print the string", add_flags};
}

}  // namespace lsys::cli
