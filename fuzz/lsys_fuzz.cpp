// Fuzz target: the .lsys and cpfg front ends and what runs after them. Any text is compiled
// as .lsys and as a cpfg file (parse and check, with its diagnostics rendered); a text that
// compiles is derived, interpreted, drawn by the turtle and meshed under small limits; a
// .lsys text that parses is formatted, and the formatted text must parse clean and format to
// itself. A user error (lsys::core::InputError) is a
// correct outcome; anything else that escapes, or a broken formatter, is a finding.
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>

#include "lsys/compiler/compile.hpp"
#include "lsys/compiler/printer.hpp"
#include "lsys/derive/derive.hpp"
#include "lsys/grow/grow.hpp"
#include "lsys/mesh/mesh.hpp"
#include "lsys/turtle/turtle.hpp"

namespace {

[[noreturn]] void finding(const char* what, const std::string& a, const std::string& b) {
  std::fprintf(stderr, "lsys_fuzz: %s\n--- first\n%s\n--- second\n%s\n", what, a.c_str(),
               b.c_str());
  std::abort();
}

void run(const lsys::ir::Program& program) {
  lsys::grow::Options o;
  o.derive.steps = std::min<std::uint32_t>(program.derivation_length, 6);
  o.derive.seed = program.seed;
  o.derive.threads = 1;
  o.derive.max_modules = 5000;
  // A cpfg file's fopen writes here, never beside the fuzzer.
  const std::filesystem::path files = std::filesystem::temp_directory_path() / "lsys-fuzz-files";
  std::filesystem::create_directories(files);
  o.derive.output_folder = files.string();
  std::ostringstream text;
  lsys::derive::write_json(text, program, lsys::grow::derive(program, o).string);
  o.turtle.max_elements = 5000;
  lsys::mesh::Options m;
  m.max_triangles = 100000;
  lsys::mesh::build(lsys::grow::grow(program, o).geometry, m);
}

void formats_to_itself(const std::string& text, const lsys::CompileOptions& options) {
  lsys::ParsedSource first = lsys::parse_source("fuzz.lsys", text, options);
  if (first.diagnostics.has_errors()) return;
  const std::string once = lsys::print(first.file, first.names);
  lsys::ParsedSource second = lsys::parse_source("fuzz.lsys", once, options);
  if (second.diagnostics.has_errors()) {
    std::ostringstream d;
    second.diagnostics.render(d, second.sources);
    finding("the formatted text does not parse", once, d.str());
  }
  const std::string twice = lsys::print(second.file, second.names);
  if (twice != once) finding("formatting is not idempotent", once, twice);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  lsys::CompileOptions options;
  options.library_paths = {LSYS_STDLIB_DIR};
  lsys::Compilation c = lsys::compile_source("fuzz.lsys", text, options);
  std::ostringstream diagnostics;
  c.diagnostics.render(diagnostics, c.sources);
  formats_to_itself(text, options);
  lsys::Compilation cpfg = lsys::compile_source("fuzz.l", text, options);
  cpfg.diagnostics.render(diagnostics, cpfg.sources);
  for (const lsys::Compilation* compiled : {&c, &cpfg}) {
    if (!compiled->program) continue;
    try {
      run(*compiled->program);
    } catch (const lsys::core::InputError&) {
    }
  }
  return 0;
}
