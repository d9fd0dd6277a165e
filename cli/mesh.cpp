// lsys mesh: .lsys → derivation → turtle → mesh → OBJ, PLY, STL or glTF file.
#include <iostream>
#include <memory>

#include <fmt/format.h>

#include "commands.hpp"
#include "lsys/export/export.hpp"

namespace lsys::cli {
namespace {

struct MeshCommand {
  std::string file, output;
  GeometryArgs geometry;
};

int run_mesh(const MeshCommand& c) {
  std::optional<exporter::Format> format = exporter::format_of(c.output);
  if (!format)
    throw UsageError(
        fmt::format("-o {}: the extension must be .obj, .ply, .stl, .glb or .gltf", c.output));
  check_output("-o", c.output, {c.file});
  Compilation comp;
  if (auto status = compile(c.file, c.geometry.compile_options(), comp)) return *status;
  mesh::Mesh m =
      mesh_of(*comp.program, c.geometry.beside(c.output), comp.program->derivation_length);
  try {
    exporter::write(m, c.output, *format);
  } catch (const exporter::ExportError& e) {
    throw IoError(e.what());
  }
  std::cerr << fmt::format("{}: {} triangles, {} vertices\n", c.output, m.triangle_count(),
                           m.vertex_count());
  return kOk;
}

std::function<int()> add_flags(CLI::App& app) {
  auto c = std::make_shared<MeshCommand>();
  app.add_option("file", c->file, "The .lsys file (or cpfg's .l file)")->required();
  app.add_option("-o,--output", c->output, "OUT.obj, .ply, .stl, .glb or .gltf")->required();
  add_geometry(app, c->geometry);
  return [c] { return run_mesh(*c); };
}

}  // namespace

Command make_mesh() {
  return {"mesh", "Derive a .lsys file and write its mesh", add_flags};
}

}  // namespace lsys::cli
