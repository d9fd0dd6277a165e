// The renderer: framing and orientation of the views (pixel boxes computed by hand beside
// each check), shading colours, point dots, composition and PNG files.
#include "lsys/render/render.hpp"
#include "lsys/core/error.hpp"

#include <array>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <doctest/doctest.h>
#include "lsys/turtle/turtle.hpp"

#include "lsys/grow/grow.hpp"
#include "support.hpp"

namespace {

using lsys::mesh::Mesh;
using lsys::render::Image;
using lsys::render::Options;
using lsys::render::Projection;
using lsys::render::RenderError;
using lsys::render::View;

using Rgb = std::array<int, 3>;

// An axis-aligned box as six quads with flat outward normals, counter-clockwise from outside.
void add_box(Mesh& m, std::array<float, 3> lo, std::array<float, 3> hi, std::array<float, 3> c) {
  for (int axis = 0; axis < 3; ++axis) {
    int u = (axis + 1) % 3, v = (axis + 2) % 3;  // u x v = +axis
    for (int side = 0; side < 2; ++side) {
      auto base = static_cast<std::uint32_t>(m.vertex_count());
      const int corners[4][2] = {{0, 0}, {1, 0}, {1, 1}, {0, 1}};
      for (const auto& k : corners) {
        std::array<float, 3> p{};
        p[axis] = side ? hi[axis] : lo[axis];
        p[u] = k[0] ? hi[u] : lo[u];
        p[v] = k[1] ? hi[v] : lo[v];
        std::array<float, 3> n{0, 0, 0};
        n[axis] = side ? 1.0f : -1.0f;
        m.positions.insert(m.positions.end(), p.begin(), p.end());
        m.normals.insert(m.normals.end(), n.begin(), n.end());
        m.colors.insert(m.colors.end(), c.begin(), c.end());
      }
      // The corners run counter-clockwise seen from +axis; the -axis face reverses them.
      std::vector<std::uint32_t> tri = side ? std::vector<std::uint32_t>{0, 1, 2, 0, 2, 3}
                                            : std::vector<std::uint32_t>{0, 2, 1, 0, 3, 2};
      for (auto t : tri) m.indices.push_back(base + t);
    }
  }
}

constexpr std::array<float, 3> kRed{1.0f, 0.1f, 0.1f};
constexpr std::array<float, 3> kBlue{0.1f, 0.1f, 1.0f};

Rgb at(const Image& img, int x, int y) {
  const std::uint8_t* p = img.rgb.data() + (static_cast<std::size_t>(y) * img.width + x) * 3;
  return {p[0], p[1], p[2]};
}
bool is_white(const Rgb& c) {
  return c[0] == 255 && c[1] == 255 && c[2] == 255;
}
bool reddish(const Rgb& c) {
  return c[0] > c[1] + 60 && c[0] > c[2] + 60;
}
bool bluish(const Rgb& c) {
  return c[2] > c[0] + 60 && c[2] > c[1] + 60;
}

struct PixelBox {
  int x0 = 1 << 30, y0 = 1 << 30, x1 = -1, y1 = -1;  // inclusive
  int count = 0;
};

// The box of the pixels that are not white.
PixelBox foreground(const Image& img) {
  PixelBox b;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x)
      if (!is_white(at(img, x, y))) {
        b.x0 = std::min(b.x0, x), b.x1 = std::max(b.x1, x);
        b.y0 = std::min(b.y0, y), b.y1 = std::max(b.y1, y);
        ++b.count;
      }
  return b;
}

void check_box(const PixelBox& b, int x0, int y0, int x1, int y1) {
  INFO("found x " << b.x0 << ".." << b.x1 << ", y " << b.y0 << ".." << b.y1);
  CHECK(std::abs(b.x0 - x0) <= 2);
  CHECK(std::abs(b.x1 - x1) <= 2);
  CHECK(std::abs(b.y0 - y0) <= 2);
  CHECK(std::abs(b.y1 - y1) <= 2);
}

Options options(View view) {
  Options o;
  o.width = o.height = 200;
  o.view = view;
  o.background = {1, 1, 1};
  return o;
}

// An L: a red slab [0,3]x[0,2]x[0,0.5] with a blue tower [2,3]x[1,2]x[0.5,1] on its
// +X +Y corner. The bounding box is [0,3]x[0,2]x[0,1], three different extents; in all three
// axis views the tower shows in the upper right, so a mirrored view puts it on the left.
Mesh l_shape() {
  Mesh m;
  add_box(m, {0, 0, 0}, {3, 2, 0.5f}, kRed);
  add_box(m, {2, 1, 0.5f}, {3, 2, 1}, kBlue);
  return m;
}

void spit(const std::filesystem::path& p, const std::string& data) {
  std::ofstream out(p, std::ios::binary);
  out << data;
}

}  // namespace

TEST_CASE("render: a red square in the XZ plane fills the framed box in the front view") {
  // The square [0,2] x {0} x [0,2], facing -Y (toward the front camera).
  Mesh m;
  for (float p : {0.f, 0.f, 0.f, 2.f, 0.f, 0.f, 2.f, 0.f, 2.f, 0.f, 0.f, 2.f})
    m.positions.push_back(p);
  for (int i = 0; i < 4; ++i) {
    m.normals.insert(m.normals.end(), {0, -1, 0});
    m.colors.insert(m.colors.end(), kRed.begin(), kRed.end());
  }
  // (0,0,0) (2,0,0) (2,0,2): seen from -Y, with +X right and +Z up, counter-clockwise.
  m.indices = {0, 1, 2, 0, 2, 3};
  Image img = lsys::render::render_mesh(m, options(View::Front));
  REQUIRE(img.width == 200);
  REQUIRE(img.height == 200);
  REQUIRE(img.rgb.size() == 200u * 200u * 3u);
  // Extent 2 x 2 fills 90% of 200 pixels: 180 px from 10 to 190 both ways.
  PixelBox b = foreground(img);
  check_box(b, 10, 10, 189, 189);
  CHECK(reddish(at(img, 100, 100)));
  CHECK(is_white(at(img, 5, 100)));

  SUBCASE("seen from behind it is still lit and red (two-sided), and mirrored in place") {
    Options o = options(View::Front);
    o.azimuth = 180;
    Image back = lsys::render::render_mesh(m, o);
    check_box(foreground(back), 10, 10, 189, 189);
    CHECK(reddish(at(back, 100, 100)));
    CHECK(at(back, 100, 100)[0] > 100);
  }
  SUBCASE("without normals the renderer computes them") {
    Mesh bare = m;
    bare.normals.clear();
    Image img2 = lsys::render::render_mesh(bare, options(View::Front));
    CHECK(at(img2, 100, 100) == at(img, 100, 100));
  }
  SUBCASE("a non-white background is kept outside the subject") {
    Options o = options(View::Front);
    o.background = {0, 0, 0};
    Image dark = lsys::render::render_mesh(m, o);
    CHECK(at(dark, 3, 3) == Rgb{0, 0, 0});
    CHECK(reddish(at(dark, 100, 100)));
  }
}

TEST_CASE("render: front, side and top views are framed and oriented") {
  Mesh m = l_shape();
  SUBCASE("front: +X right, +Z up") {
    Image img = lsys::render::render_mesh(m, options(View::Front));
    // Extents X 3, Z 1: 60 px a unit (180/3 < 180/1); 180 x 60 px centred: x 10..190,
    // y 70..130.
    check_box(foreground(img), 10, 70, 189, 129);
    // Tower: x 2..3 -> 130..190, z 0.5..1 -> rows 70..100.
    CHECK(bluish(at(img, 160, 85)));
    CHECK(is_white(at(img, 70, 85)));  // above the slab, left of the tower
    CHECK(reddish(at(img, 70, 115)));  // slab: rows 100..130
  }
  SUBCASE("side: from +X, +Y right, +Z up") {
    Image img = lsys::render::render_mesh(m, options(View::Side));
    // Extents Y 2, Z 1: 90 px a unit; 180 x 90 px: x 10..190, y 55..145.
    check_box(foreground(img), 10, 55, 189, 144);
    // Tower: y 1..2 -> 100..190, z 0.5..1 -> rows 55..100.
    CHECK(bluish(at(img, 145, 77)));
    CHECK(is_white(at(img, 55, 77)));
    CHECK(reddish(at(img, 55, 122)));
  }
  SUBCASE("top: from +Z, +X right, +Y up") {
    Image img = lsys::render::render_mesh(m, options(View::Top));
    // Extents X 3, Y 2: 60 px a unit; 180 x 120 px: x 10..190, y 40..160.
    check_box(foreground(img), 10, 40, 189, 159);
    // Tower: x 2..3 -> 130..190, y 1..2 -> rows 40..100 (+Y up).
    CHECK(bluish(at(img, 160, 70)));
    CHECK(reddish(at(img, 70, 70)));
    CHECK(reddish(at(img, 160, 130)));
  }
  SUBCASE("azimuth 90 is the side view and elevation 90 the top view") {
    Options o = options(View::Front);
    o.azimuth = 90;
    CHECK(lsys::render::render_mesh(m, o).rgb ==
          lsys::render::render_mesh(m, options(View::Side)).rgb);
    o.azimuth = 0;
    o.elevation = 90;
    CHECK(lsys::render::render_mesh(m, o).rgb ==
          lsys::render::render_mesh(m, options(View::Top)).rgb);
  }
  SUBCASE("a roll of 90 turns the front view anticlockwise: +Z right, +X down") {
    Options o = options(View::Front);
    o.roll = 90;
    Image img = lsys::render::render_mesh(m, o);
    // Extents Z 1 across, X 3 down: 60 px a unit; 60 x 180 px: x 70..130, y 10..190.
    check_box(foreground(img), 70, 10, 129, 189);
    // Tower: x 2..3 -> rows 130..190, z 0.5..1 -> columns 100..130; slab z 0..0.5.
    CHECK(bluish(at(img, 115, 160)));
    CHECK(is_white(at(img, 115, 40)));
    CHECK(reddish(at(img, 85, 40)));
  }
  SUBCASE("iso frames a full box centred") {
    Mesh box;
    add_box(box, {0, 0, 0}, {3, 2, 1}, kRed);
    Image img = lsys::render::render_mesh(box, options(View::Iso));
    PixelBox b = foreground(img);
    // The projected box is symmetric about its centre, which lands on the image centre; the
    // limiting extent spans 180 px.
    CHECK(std::abs((b.x0 + b.x1) / 2.0 - 99.5) <= 2);
    CHECK(std::abs((b.y0 + b.y1) / 2.0 - 99.5) <= 2);
    CHECK(((b.x1 - b.x0 + 1 >= 176) || (b.y1 - b.y0 + 1 >= 176)));
  }
}

TEST_CASE("render: perspective shows the subject centred and inside the image") {
  Mesh m;
  add_box(m, {-1, -1, -1}, {1, 1, 1}, kRed);
  Options o = options(View::Front);
  o.projection = Projection::Perspective;
  Image img = lsys::render::render_mesh(m, o);
  PixelBox b = foreground(img);
  // The camera sits on the -Y axis through the centre: the silhouette is symmetric.
  CHECK(std::abs((b.x0 + b.x1) / 2.0 - 99.5) <= 2);
  CHECK(std::abs((b.y0 + b.y1) / 2.0 - 99.5) <= 2);
  // The bounding sphere fits in 90% of the field: nothing within 10 px of the border. The
  // nearest face (y = -1) at distance D - 1, D = sqrt(3) / sin(atan(0.9 tan 15 deg)), spans
  // 1 / ((D - 1) tan 15 deg) = 0.584 of the height: about 117 px.
  CHECK(b.x0 >= 10);
  CHECK(b.y0 >= 10);
  CHECK(b.x1 <= 189);
  CHECK(b.y1 <= 189);
  CHECK(std::abs((b.x1 - b.x0 + 1) - 117) <= 3);
  CHECK(reddish(at(img, 100, 100)));
}

TEST_CASE("render: points make dots where the framing puts them") {
  // Corners of [0,2] x {0} x [0,2] and its centre, in the front view: x 0..2 -> 10..190,
  // z 0..2 -> rows 190..10.
  std::vector<float> xyz{0, 0, 0, 2, 0, 0, 0, 0, 2, 2, 0, 2, 1, 0, 1};
  Options o = options(View::Front);
  o.point_size = 4;
  Image img = lsys::render::render_points(xyz, {}, o);
  // A dot of diameter 4 around a pixel corner covers the 2 x 2 pixels touching it.
  const int spots[5][2] = {{10, 190}, {190, 190}, {10, 10}, {190, 10}, {100, 100}};
  for (const auto& s : spots)
    for (int dy = -1; dy <= 0; ++dy)
      for (int dx = -1; dx <= 0; ++dx) {
        INFO("dot at " << s[0] << "," << s[1]);
        CHECK(!is_white(at(img, s[0] + dx, s[1] + dy)));
      }
  CHECK(is_white(at(img, 55, 55)));
  CHECK(is_white(at(img, 100, 55)));
  // Five discs of area pi 2^2 ~ 12.6 px each.
  PixelBox b = foreground(img);
  CHECK(b.count >= 5 * 8);
  CHECK(b.count <= 5 * 25);
  check_box(b, 8, 8, 191, 191);

  SUBCASE("colours per point") {
    std::vector<float> rgb{1, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
    Image c = lsys::render::render_points(xyz, rgb, o);
    CHECK(reddish(at(c, 10, 189)));
    CHECK(bluish(at(c, 189, 10)));
  }
  SUBCASE("mismatched colours are an error") {
    CHECK_THROWS_AS(lsys::render::render_points(xyz, {1, 0, 0}, o), RenderError);
  }
}

TEST_CASE("render: invalid sizes and inputs throw") {
  Mesh m = l_shape();
  for (auto [w, h] : {std::pair{0, 100}, std::pair{100, -1}, std::pair{16385, 10}}) {
    Options o = options(View::Front);
    o.width = w;
    o.height = h;
    CHECK_THROWS_AS(lsys::render::render_mesh(m, o), RenderError);
    CHECK_THROWS_AS(lsys::render::render_points({0, 0, 0}, {}, o), RenderError);
  }
  Mesh bad = m;
  bad.indices.push_back(100000);
  bad.indices.push_back(0);
  bad.indices.push_back(1);
  CHECK_THROWS_AS(lsys::render::render_mesh(bad, options(View::Front)), RenderError);
  Mesh nan = m;
  nan.positions[0] = std::numeric_limits<float>::quiet_NaN();
  CHECK_THROWS_AS(lsys::render::render_mesh(nan, options(View::Front)), RenderError);
  // An empty mesh is the background alone.
  Image empty = lsys::render::render_mesh(Mesh{}, options(View::Front));
  CHECK(foreground(empty).count == 0);
}

TEST_CASE("render: PNG round trip through a temporary file") {
  auto dir = lsys::test::fresh_dir("render-png");
  Image img;
  img.width = 7;
  img.height = 5;
  for (int i = 0; i < 7 * 5 * 3; ++i) img.rgb.push_back(static_cast<std::uint8_t>(i * 37 % 256));
  auto path = (dir / "a.png").string();
  lsys::render::write_png(img, path);
  Image back = lsys::render::read_png(path);
  CHECK(back.width == 7);
  CHECK(back.height == 5);
  CHECK(back.rgb == img.rgb);
  // Only the target is left.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) (void)e, ++files;
  CHECK(files == 1);
  // A folder that does not exist: an error and no file.
  CHECK_THROWS_AS(lsys::render::write_png(img, (dir / "no" / "b.png").string()),
                  lsys::core::IoError);
  CHECK(!std::filesystem::exists(dir / "no"));
  // A malformed image is refused before anything is written.
  Image broken = img;
  broken.rgb.pop_back();
  CHECK_THROWS_AS(lsys::render::write_png(broken, (dir / "c.png").string()), RenderError);
  files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) (void)e, ++files;
  CHECK(files == 1);
  // Not a PNG.
  spit(dir / "d.png", "hello");
  CHECK_THROWS_AS(lsys::render::read_png((dir / "d.png").string()), RenderError);
  std::filesystem::remove_all(dir);
}

TEST_CASE("render: side by side and contact sheets") {
  auto solid = [](int w, int h, std::uint8_t v) {
    Image i;
    i.width = w;
    i.height = h;
    i.rgb.assign(static_cast<std::size_t>(w) * h * 3, v);
    return i;
  };
  Image a = solid(30, 20, 255), b = solid(50, 40, 200);
  Image s = lsys::render::side_by_side({a, b});
  CHECK(s.width == 80);
  CHECK(s.height == 40);
  // b starts at x 30; a is centred in the height 40 (rows 10..30), white around it.
  CHECK(at(s, 30, 0) == Rgb{200, 200, 200});
  CHECK(at(s, 10, 5) == Rgb{255, 255, 255});

  Image labelled = lsys::render::side_by_side({a, b}, {"Ab", "front"});
  CHECK(labelled.width == 80);
  CHECK(labelled.height == 40 + lsys::render::kLabelHeight);
  // Dark ink in the label strip above each image, on the white background.
  auto darkest = [&](int x0, int x1) {
    int d = 255;
    for (int y = 0; y < lsys::render::kLabelHeight; ++y)
      for (int x = x0; x < x1; ++x) d = std::min(d, at(labelled, x, y)[0]);
    return d;
  };
  CHECK(darkest(0, 30) < 60);
  CHECK(darkest(30, 80) < 60);

  Image sheet = lsys::render::contact_sheet({a, b, a, b, a}, {"1", "2", "3", "4", "5"}, 3);
  // Cells of the largest image (50 x 40) plus the label strip; 3 columns, 2 rows.
  CHECK(sheet.width == 3 * 50);
  CHECK(sheet.height == 2 * (40 + lsys::render::kLabelHeight));
  Image dark = lsys::render::contact_sheet({a}, {"X"}, 3, {0, 0, 0});
  CHECK(dark.width == 30);  // no empty columns
  int brightest = 0;
  for (int y = 0; y < lsys::render::kLabelHeight; ++y)
    for (int x = 0; x < 30; ++x) brightest = std::max(brightest, at(dark, x, y)[0]);
  CHECK(brightest > 200);  // light text on a dark background

  CHECK_THROWS_AS(lsys::render::contact_sheet({a, b}, {"1"}, 2), RenderError);
  CHECK_THROWS_AS(lsys::render::contact_sheet({a, b}, {"1", "2"}, 0), RenderError);
  CHECK_THROWS_AS(lsys::render::side_by_side({}), RenderError);
}

TEST_CASE("render: a known figure, the turtle's unit square, lands in the framed pixel box") {
  // F+F+F+F at 90 degrees with width 0.1 spans x in [-1.05, 0.05] and z in [-0.05, 1.05]:
  // a 1.1 x 1.1 square, framed to 90% of a 200 x 200 image, so its pixels fill [10, 190).
  lsys::ir::Program p = lsys::test::compile_ok("angle: 90\naxiom: !(0.1) F+F+F+F\n");
  lsys::geom::Geometry g = lsys::grow::grow(p, {}).geometry;
  lsys::render::Options o;
  o.width = o.height = 200;
  lsys::render::Image image = lsys::render::render_mesh(lsys::mesh::build(g), o);
  int x0 = 200, x1 = -1, y0 = 200, y1 = -1;
  for (int y = 0; y < 200; ++y)
    for (int x = 0; x < 200; ++x) {
      const std::uint8_t* px = &image.rgb[static_cast<std::size_t>(y * 200 + x) * 3];
      if (px[0] > 240 && px[1] > 240 && px[2] > 240) continue;
      x0 = std::min(x0, x), x1 = std::max(x1, x), y0 = std::min(y0, y), y1 = std::max(y1, y);
    }
  CHECK(std::abs(x0 - 10) <= 2);
  CHECK(std::abs(x1 - 189) <= 2);
  CHECK(std::abs(y0 - 10) <= 2);
  CHECK(std::abs(y1 - 189) <= 2);
  // The middle of the square is empty: it is a frame of four branches, not a filled plate.
  const std::uint8_t* centre = &image.rgb[static_cast<std::size_t>(100 * 200 + 100) * 3];
  CHECK(centre[0] > 240);
}

TEST_CASE("render: an explicit frame shares one camera between pictures") {
  // The unit square F+F+F+F framed by a box twice its size covers half as many pixels across.
  lsys::ir::Program p = lsys::test::compile_ok("angle: 90\naxiom: !(0.1) F+F+F+F\n");
  lsys::mesh::Mesh m = lsys::mesh::build(lsys::grow::grow(p, {}).geometry);
  auto width_of = [&](const lsys::render::Options& o) {
    lsys::render::Image image = lsys::render::render_mesh(m, o);
    int x0 = o.width, x1 = -1;
    for (int y = 0; y < o.height; ++y)
      for (int x = 0; x < o.width; ++x) {
        const std::uint8_t* px = &image.rgb[static_cast<std::size_t>(y * o.width + x) * 3];
        if (px[0] > 240 && px[1] > 240 && px[2] > 240) continue;
        x0 = std::min(x0, x), x1 = std::max(x1, x);
      }
    return x1 - x0 + 1;
  };
  lsys::render::Options o;
  o.width = o.height = 200;
  int own = width_of(o);
  o.frame = std::array<double, 6>{-1.6, -0.55, -0.6, 0.6, 0.55, 1.6};  // 2.2 wide, centred alike
  int shared = width_of(o);
  CHECK(own == doctest::Approx(180).epsilon(0.03));
  CHECK(shared == doctest::Approx(90).epsilon(0.05));
}
