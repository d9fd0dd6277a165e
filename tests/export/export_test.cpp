// The mesh exporters: every format read back equal to what was written, the binary layouts
// checked field by field, atomic writes.
#include "export/export_support.hpp"

using namespace lsys::test::exporting;

TEST_CASE("export: format_of goes by the extension, in any case") {
  using lsys::exporter::format_of;
  CHECK(format_of("a.obj") == Format::Obj);
  CHECK(format_of("dir/a.OBJ") == Format::Obj);
  CHECK(format_of("a.Ply") == Format::Ply);
  CHECK(format_of("/x/y.stl") == Format::Stl);
  CHECK(format_of("tree.GLB") == Format::Glb);
  CHECK(format_of("tree.glTF") == Format::Gltf);
  CHECK(!format_of("tree"));
  CHECK(!format_of("tree.objx"));
  CHECK(!format_of("tree.obj.bak"));
  CHECK(!format_of("dir.obj/tree"));
  CHECK(!format_of(""));
}

TEST_CASE("export: the test meshes are closed and face outward") {
  CHECK(faces_outward(tetrahedron()));
  CHECK(faces_outward(cube()));
  // Each cube face's stored normal is its geometric normal.
  Mesh c = cube();
  for (std::size_t t = 0; t < c.triangle_count(); ++t) {
    std::vector<float> n = geometric_normal(c, t);
    const float* stored = c.normals.data() + 3 * c.indices[3 * t];
    for (int i = 0; i < 3; ++i) CHECK(std::abs(n[i] - stored[i]) < kExact);
  }
}

TEST_CASE("export: every format reads back what it wrote") {
  Scratch dir_scratch("round-trip");
  const fs::path& dir = dir_scratch.path;
  for (Format f : kFormats) {
    const std::vector<std::pair<std::string, Mesh>> meshes = {{"tetrahedron", tetrahedron()},
                                                              {"cube", cube()}};
    for (const auto& [name, m] : meshes) {
      fs::path p = dir / (name + extension(f));
      INFO(p.string());
      lsys::exporter::write(m, p.string(), f);
      check_round_trip(m, lsys::exporter::read(p.string(), f), f);
    }
  }
  // A name with a space: the OBJ names its library with the rest of the line.
  lsys::exporter::write(cube(), (dir / "a cube.obj").string(), Format::Obj);
  check_round_trip(cube(), lsys::exporter::read((dir / "a cube.obj").string(), Format::Obj),
                   Format::Obj);
  fs::remove(dir / "a cube.obj");
  fs::remove(dir / "a cube.mtl");
  // Only the files themselves (and the OBJ material libraries): no temporaries left.
  CHECK(listing(dir) ==
        std::set<std::string>{"cube.glb", "cube.gltf", "cube.mtl", "cube.obj", "cube.ply",
                              "cube.stl", "tetrahedron.glb", "tetrahedron.gltf", "tetrahedron.mtl",
                              "tetrahedron.obj", "tetrahedron.ply", "tetrahedron.stl"});
}

TEST_CASE("export: an empty mesh is a valid file of every format") {
  Scratch dir_scratch("empty");
  const fs::path& dir = dir_scratch.path;
  for (Format f : kFormats) {
    fs::path p = dir / (std::string("empty") + extension(f));
    INFO(p.string());
    lsys::exporter::write(Mesh{}, p.string(), f);
    Mesh back = lsys::exporter::read(p.string(), f);
    CHECK(back.triangle_count() == 0);
    CHECK(back.vertex_count() == 0);
  }
  CHECK(fs::file_size(dir / "empty.stl") == 84);  // header and a zero count
  // glTF: one scene and nothing else (accessors and buffers cannot be empty, and an empty node
  // is reported by the validator).
  auto doc = nlohmann::json::parse(slurp(dir / "empty.gltf"));
  CHECK(doc["asset"]["version"] == "2.0");
  CHECK(doc["scenes"].size() == 1);
  CHECK(doc["scene"] == 0);
  CHECK(!doc.contains("nodes"));
  CHECK(!doc.contains("meshes"));
  CHECK(!doc.contains("buffers"));
  std::string glb = slurp(dir / "empty.glb");
  REQUIRE(glb.size() >= 20);
  CHECK(u32_at(glb, 8) == glb.size());
  CHECK(12 + 8 + u32_at(glb, 12) == glb.size());  // a JSON chunk only
}

TEST_CASE("export: missing normals and colours are filled in") {
  Scratch dir_scratch("fill");
  const fs::path& dir = dir_scratch.path;
  Mesh bare = cube();
  bare.normals.clear();
  bare.colors.clear();
  // Each cube vertex belongs to one face, so its area-weighted normal is that face's.
  Mesh want = cube();
  want.colors.assign(want.positions.size(), 1.0f);
  for (Format f : {Format::Obj, Format::Ply, Format::Glb, Format::Gltf}) {
    fs::path p = dir / (std::string("bare") + extension(f));
    INFO(p.string());
    lsys::exporter::write(bare, p.string(), f);
    check_round_trip(want, lsys::exporter::read(p.string(), f), f);
  }
}

TEST_CASE("export: normals are written unit length") {
  Scratch dir_scratch("unit");
  const fs::path& dir = dir_scratch.path;
  Mesh m = tetrahedron();
  for (float& n : m.normals) n *= 3;
  lsys::exporter::write(m, (dir / "t.ply").string(), Format::Ply);
  Mesh back = lsys::exporter::read((dir / "t.ply").string(), Format::Ply);
  CHECK(max_difference(back.normals, tetrahedron().normals) <= kExact);
}

TEST_CASE("export: the STL facet normal is the geometric normal, not the vertex normals") {
  Scratch dir_scratch("stl");
  const fs::path& dir = dir_scratch.path;
  Mesh m;
  m.positions = {0, 0, 0, 2, 0, 0, 0, 3, 0};
  m.normals = {1, 0, 0, 1, 0, 0, 1, 0, 0};  // deliberately wrong
  m.colors = {1, 1, 1, 1, 1, 1, 1, 1, 1};
  m.indices = {0, 1, 2};
  lsys::exporter::write(m, (dir / "one.stl").string(), Format::Stl);
  std::string bytes = slurp(dir / "one.stl");
  REQUIRE(bytes.size() == 84 + 50);
  CHECK(bytes.substr(0, 5) != "solid");  // not mistaken for ASCII STL
  CHECK(u32_at(bytes, 80) == 1);
  // (2,0,0) x (0,3,0) = (0,0,6): the unit normal is +z.
  CHECK(f32_at(bytes, 84) == 0.0f);
  CHECK(f32_at(bytes, 88) == 0.0f);
  CHECK(f32_at(bytes, 92) == 1.0f);
  CHECK(f32_at(bytes, 84 + 12 + 12) == 2.0f);  // second vertex x
  CHECK(bytes[132] == 0);                      // attribute byte count
  CHECK(bytes[133] == 0);

  Mesh t = tetrahedron();
  lsys::exporter::write(t, (dir / "t.stl").string(), Format::Stl);
  bytes = slurp(dir / "t.stl");
  REQUIRE(bytes.size() == 84 + 50 * t.triangle_count());
  for (std::size_t k = 0; k < t.triangle_count(); ++k) {
    std::vector<float> n = geometric_normal(t, k);
    for (int i = 0; i < 3; ++i) CHECK(std::abs(f32_at(bytes, 84 + 50 * k + 4 * i) - n[i]) < kExact);
  }
}

TEST_CASE("export: the GLB container's fields and the accessors' bounds") {
  Scratch dir_scratch("glb");
  const fs::path& dir = dir_scratch.path;
  for (const Mesh& m : {tetrahedron(), cube()}) {
    fs::path p = dir / "m.glb";
    lsys::exporter::write(m, p.string(), Format::Glb);
    std::string bytes = slurp(p);
    REQUIRE(bytes.size() >= 28);
    CHECK(bytes.substr(0, 4) == "glTF");
    CHECK(u32_at(bytes, 4) == 2);
    CHECK(u32_at(bytes, 8) == bytes.size());
    std::uint32_t json_length = u32_at(bytes, 12);
    CHECK(json_length % 4 == 0);
    CHECK(bytes.substr(16, 4) == "JSON");
    REQUIRE(20 + json_length + 8 <= bytes.size());
    std::uint32_t bin_length = u32_at(bytes, 20 + json_length);
    CHECK(bin_length % 4 == 0);
    CHECK(bytes.substr(24 + json_length, 4) == std::string("BIN\0", 4));
    CHECK(12 + 8 + json_length + 8 + bin_length == bytes.size());

    // The buffer: 3 float VEC3 arrays per vertex, a uint32 per index.
    std::size_t buffer = 36 * m.vertex_count() + 4 * m.indices.size();
    CHECK(bin_length == buffer);
    auto doc = nlohmann::json::parse(bytes.substr(20, json_length));
    CHECK(doc["asset"]["version"] == "2.0");
    CHECK(doc["asset"]["generator"] == "lsys");
    CHECK(doc["buffers"][0]["byteLength"] == buffer);
    CHECK(!doc["buffers"][0].contains("uri"));
    for (const auto& view : doc["bufferViews"])
      CHECK(view["byteLength"].get<std::uint64_t>() % 4 == 0);
    CHECK(doc["bufferViews"][0]["target"] == 34962);
    CHECK(doc["bufferViews"][3]["target"] == 34963);
    const auto& pbr = doc["materials"][0]["pbrMetallicRoughness"];
    CHECK(pbr["baseColorFactor"] == nlohmann::json({1.0, 1.0, 1.0, 1.0}));
    CHECK(pbr["metallicFactor"] == 0.0);
    CHECK(pbr["roughnessFactor"] == 0.9);

    // POSITION min/max, exactly the bounds of the positions.
    const auto& attributes = doc["meshes"][0]["primitives"][0]["attributes"];
    const auto& position = doc["accessors"][attributes["POSITION"].get<std::size_t>()];
    for (int i = 0; i < 3; ++i) {
      float lo = INFINITY, hi = -INFINITY;
      for (std::size_t v = 0; v < m.vertex_count(); ++v) {
        lo = std::min(lo, m.positions[3 * v + i]);
        hi = std::max(hi, m.positions[3 * v + i]);
      }
      CHECK(position["min"][i].get<float>() == lo);
      CHECK(position["max"][i].get<float>() == hi);
    }
    CHECK(position["count"] == m.vertex_count());
    CHECK(doc["accessors"][doc["meshes"][0]["primitives"][0]["indices"].get<std::size_t>()]
             ["componentType"] == 5125);
  }
}

TEST_CASE("export: the .gltf embeds its buffer as a base64 data URI") {
  Scratch dir_scratch("gltf");
  const fs::path& dir = dir_scratch.path;
  Mesh m = cube();
  lsys::exporter::write(m, (dir / "c.gltf").string(), Format::Gltf);
  auto doc = nlohmann::json::parse(slurp(dir / "c.gltf"));
  std::string uri = doc["buffers"][0]["uri"];
  CHECK(uri.starts_with("data:application/octet-stream;base64,"));
  // 4 base64 characters per 3 bytes, padded.
  std::size_t length = doc["buffers"][0]["byteLength"];
  CHECK(uri.size() - std::strlen("data:application/octet-stream;base64,") == (length + 2) / 3 * 4);
  const auto& position = doc["accessors"][0];
  // The cube spans centre +- 0.75: x 0.5, y -1.25, z 2.
  CHECK(position["min"] == nlohmann::json({-0.25, -2.0, 1.25}));
  CHECK(position["max"] == nlohmann::json({1.25, -0.5, 2.75}));
}

TEST_CASE("export: the OBJ writes one material per colour into its MTL") {
  Scratch dir_scratch("obj");
  const fs::path& dir = dir_scratch.path;
  lsys::exporter::write(cube(), (dir / "c.obj").string(), Format::Obj);
  std::string obj = slurp(dir / "c.obj");
  std::string mtl = slurp(dir / "c.mtl");
  CHECK(obj.find("mtllib c.mtl\n") != std::string::npos);
  CHECK(obj.find("f 1//1 2//2 3//3\n") != std::string::npos);
  auto count = [](const std::string& text, const std::string& word) {
    std::size_t n = 0;
    for (std::size_t at = text.find(word); at != std::string::npos; at = text.find(word, at + 1))
      ++n;
    return n;
  };
  CHECK(count(mtl, "newmtl ") == 6);  // six face colours
  CHECK(count(obj, "usemtl ") == 6);  // each face's two triangles are adjacent
  CHECK(count(obj, "\nv ") == 24);
  CHECK(count(obj, "\nvn ") == 24);
  CHECK(count(obj, "\nf ") == 12);
  // Face +x (axis 0): (0 + 1) / 4 = 0.25 → 64 = 0x40, 0.8 → 204 = 0xcc, 0.5 → 128 = 0x80.
  CHECK(mtl.find("newmtl lsys_40cc80\n") != std::string::npos);
}

TEST_CASE("export: a failed write throws and leaves no file behind") {
  Scratch dir_scratch("fail");
  const fs::path& dir = dir_scratch.path;
  fs::path missing = dir / "no" / "such" / "folder";
  for (Format f : kFormats) {
    fs::path p = missing / (std::string("t") + extension(f));
    INFO(p.string());
    // The first file that cannot be written is named: for OBJ, its material library.
    std::string error = write_error(tetrahedron(), p, f);
    CHECK(error.find(fs::path(p).replace_extension().string() + ".") != std::string::npos);
    CHECK(!fs::exists(p));
  }
  CHECK(!fs::exists(dir / "no"));

  // The target is a folder: the temporary is written, the rename fails, the temporary goes.
  for (Format f : kFormats) {
    fs::path p = dir / (std::string("folder") + extension(f));
    fs::create_directory(p);
    INFO(p.string());
    CHECK(write_error(tetrahedron(), p, f).find(p.string()) != std::string::npos);
    CHECK(fs::is_directory(p));
  }
  std::set<std::string> left = listing(dir);
  left.erase("folder.mtl");  // the OBJ's library is renamed before the OBJ fails
  CHECK(left == std::set<std::string>{"folder.obj", "folder.ply", "folder.stl", "folder.glb",
                                      "folder.gltf"});

  // Invalid meshes are refused before anything is written.
  Mesh bad_index = tetrahedron();
  bad_index.indices[4] = 4;
  Mesh bad_size = tetrahedron();
  bad_size.positions.pop_back();
  Mesh bad_normals = tetrahedron();
  bad_normals.normals.resize(6);
  Mesh bad_number = tetrahedron();
  bad_number.positions[5] = NAN;
  Scratch clean_scratch("fail-clean");
  const fs::path& clean = clean_scratch.path;
  for (const Mesh& m : {bad_index, bad_size, bad_normals, bad_number}) {
    for (Format f : kFormats) {
      fs::path p = clean / (std::string("bad") + extension(f));
      CHECK(write_error(m, p, f).find(p.string()) != std::string::npos);
    }
  }
  CHECK(listing(clean).empty());
}

TEST_CASE("export: writing over a file replaces it") {
  Scratch dir_scratch("replace");
  const fs::path& dir = dir_scratch.path;
  for (Format f : kFormats) {
    fs::path p = dir / (std::string("m") + extension(f));
    lsys::exporter::write(cube(), p.string(), f);
    lsys::exporter::write(tetrahedron(), p.string(), f);
    check_round_trip(tetrahedron(), lsys::exporter::read(p.string(), f), f);
  }
  CHECK(listing(dir).size() == 6);  // five files and one material library
}
