#include "common.hpp"

#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <fmt/format.h>

#include "lsys/grow/grow.hpp"
#include "lsys/turtle/turtle.hpp"

namespace lsys::cli {

namespace fs = std::filesystem;

namespace {

std::vector<std::pair<std::string, double>> parse_defines(const std::vector<std::string>& ds) {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& d : ds) {
    std::size_t eq = d.find('=');
    if (eq == std::string::npos || eq == 0)
      throw UsageError(fmt::format("-D {}: expected NAME=VALUE", d));
    std::string value = d.substr(eq + 1);
    char* end = nullptr;
    double v = std::strtod(value.c_str(), &end);
    if (value.empty() || *end != '\0' || !std::isfinite(v))
      throw UsageError(fmt::format("-D {}: '{}' is not a number", d, value));
    out.emplace_back(d.substr(0, eq), v);
  }
  return out;
}

}  // namespace

void DeriveArgs::add_to(CLI::App& app) {
  app.add_option("-n,--derivation-length", steps,
                 "Derivation steps (overrides 'derivation length:')");
  app.add_option("-D,--define", defines, "Override a define: NAME=VALUE (repeatable)");
  app.add_option("--seed", seed, "Seed of random choices (overrides 'seed:')");
  app.add_option("--threads", threads, "Threads (default: every core)")
      ->check(CLI::Range(1u, 1024u));
  add_dialect(app, dialect);
  app.add_option("--max-modules", max_modules,
                 fmt::format("Stop with an error when a step would pass N modules (default {}, "
                             "sized to this machine's memory)",
                             derive::default_max_modules()))
      ->check(CLI::PositiveNumber);
}

CompileOptions DeriveArgs::compile_options() const {
  CompileOptions o;
  o.defines = parse_defines(defines);
  o.derivation_length = steps;
  o.seed = seed;
  o.dialect = dialect_of(dialect);
  return o;
}

GeometryArgs GeometryArgs::beside(const std::string& output) const {
  GeometryArgs g = *this;
  const std::string folder = std::filesystem::path(output).parent_path().string();
  g.derive.output_folder = folder.empty() ? "." : folder;
  return g;
}

CompileOptions GeometryArgs::compile_options() const {
  CompileOptions o = derive.compile_options();
  o.cpfg_window = true;
  return o;
}

void add_dialect(CLI::App& app, std::string& dialect) {
  app.add_option("--dialect", dialect,
                 "The language of the file: auto (a file named *.l is cpfg's), lsys or cpfg")
      ->check(CLI::IsMember({"auto", "lsys", "cpfg"}));
}

Dialect dialect_of(const std::string& flag) {
  return flag == "lsys" ? Dialect::Lsys : flag == "cpfg" ? Dialect::Cpfg : Dialect::Auto;
}

derive::Options DeriveArgs::derive_options(const ir::Program& p) const {
  derive::Options o;
  o.steps = p.derivation_length;
  o.seed = p.seed;
  o.threads = threads;
  o.max_modules = max_modules;
  o.output_folder = output_folder;
  // Progress on a terminal, once a derivation has run for half a second.
  if (isatty(STDERR_FILENO)) {
    auto start = std::chrono::steady_clock::now();
    std::uint32_t total = o.steps;
    o.progress = [start, total](std::uint32_t step, std::uint64_t modules) {
      if (std::chrono::steady_clock::now() - start < std::chrono::milliseconds(500)) return;
      std::cerr << fmt::format("\rlsys: step {}/{}: {} modules", step, total, modules)
                << (step == total ? "\r\033[K" : "") << std::flush;
    };
  }
  return o;
}

void add_geometry(CLI::App& app, GeometryArgs& g) {
  g.derive.add_to(app);
  CLI::Option* frustums =
      app.add_flag("--frustums", g.frustums, "One truncated cone per segment, as the paper does");
  app.add_flag("--tubes", g.tubes, "Generalized cylinders along each unbranched chain (default)")
      ->excludes(frustums);
  app.add_option("--tube-sides", g.tube_sides, "Vertices around a branch")
      ->check(CLI::Range(3, 64));
  app.add_option("--width-scale", g.width_scale, "Multiply every '!' width by S")
      ->check(CLI::PositiveNumber);
  app.add_option("--max-triangles", g.max_triangles,
                 fmt::format("Stop with an error when the mesh would pass N triangles (default "
                             "{}, sized to this machine's memory)",
                             mesh::default_max_triangles()))
      ->check(CLI::PositiveNumber);
}

geom::Geometry geometry_of(const ir::Program& p, const GeometryArgs& g, std::uint32_t steps) {
  grow::Options o;
  o.derive = g.derive.derive_options(p);
  o.derive.steps = steps;
  o.turtle.width_scale = g.width_scale;
  return grow::grow(p, o).geometry;
}

mesh::Options mesh_options(const GeometryArgs& g) {
  mesh::Options m;
  m.style = g.frustums ? mesh::BranchStyle::Frustums : mesh::BranchStyle::Tubes;
  m.tube_sides = g.tube_sides;
  m.max_triangles = g.max_triangles;
  return m;
}

mesh::Mesh mesh_of(const ir::Program& p, const GeometryArgs& g, std::uint32_t steps) {
  return mesh::build(geometry_of(p, g, steps), mesh_options(g));
}

std::vector<std::pair<std::string, core::Up>> up_axes() {
  return {{"z", core::Up::Z}, {"y", core::Up::Y}, {"x", core::Up::X}};
}

std::optional<int> compile(const std::string& file, const CompileOptions& options,
                           Compilation& out) {
  out = compile_file(file, options);
  if (!out.unreadable.empty()) {
    std::cerr << fmt::format("lsys: cannot read '{}': {}\n", file, out.unreadable);
    return kIo;
  }
  out.diagnostics.render(std::cerr, out.sources);
  if (out.diagnostics.has_errors()) return kInvalid;
  if (!out.unknown_defines.empty())
    throw UsageError(
        fmt::format("-D {}: '{}' has no define of that name", out.unknown_defines.front(), file));
  return std::nullopt;
}

std::string lower_extension(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& ch : e) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return e;
}

bool is_cloud(const std::string& path) {
  for (const char* e :
       {".xyz", ".txt", ".asc", ".csv", ".ply", ".pts", ".ptx", ".las", ".laz", ".e57"})
    if (lower_extension(path) == e) return true;
  return false;
}

namespace {

// `folder`, where `path` (given with `option`) is to be written, exists and may be written.
void check_folder(const std::string& option, const std::string& path, const fs::path& folder) {
  std::error_code ec;
  const fs::path f = folder.empty() ? fs::path(".") : folder;
  if (!fs::is_directory(f, ec))
    throw IoError(fmt::format("cannot write '{}' ({}): the folder '{}' does not exist", path,
                              option, f.string()));
  if (::access(f.c_str(), W_OK) != 0)
    throw IoError(fmt::format("cannot write '{}' ({}): the folder '{}' is not writable", path,
                              option, f.string()));
}

}  // namespace

void check_output(const std::string& option, const std::string& output,
                  const std::vector<std::string>& inputs) {
  if (output.empty()) return;
  std::error_code ec;
  for (const std::string& in : inputs)
    if (fs::exists(output, ec) && fs::equivalent(output, in, ec))
      throw UsageError(fmt::format("{} {} names an input file", option, output));
  check_folder(option, output, fs::path(output).parent_path());
}

void check_output_folder(const std::string& option, const std::string& folder) {
  if (folder.empty()) return;
  std::error_code ec;
  if (fs::is_directory(folder, ec)) {
    check_folder(option, folder, folder);
  } else {
    check_folder(option, folder, fs::path(folder).lexically_normal().parent_path());
  }
}

Outputs::~Outputs() {
  std::error_code ec;
  for (const std::string& p : written_) fs::remove_all(p, ec);
}

void Outputs::write(const std::string& path, const std::function<void()>& write) {
  std::error_code ec;
  const bool existed = fs::exists(path, ec);
  write();
  if (!existed || !fs::is_directory(path, ec)) written_.push_back(path);
}

std::string examples_dir() {
  if (const char* env = std::getenv("LSYS_EXAMPLES")) return env;
  return LSYS_EXAMPLES_DIR;
}

std::string trees_dir() {
  if (const char* env = std::getenv("LSYS_TREES")) return env;
  return LSYS_TREES_DIR;
}

}  // namespace lsys::cli
