// Meshes and point clouds through OSMesa with the fixed-function pipeline. Lighting is
// computed per vertex on the CPU (exact hemisphere ambient plus one directional light), once
// for the front side and once for the back side of every vertex; the two sides are drawn in
// two passes with face culling, so a polygon seen from behind is lit with its flipped normal.
// The camera and its framing: see camera.hpp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include <fmt/format.h>

#include "camera.hpp"
#include "lsys/render/render.hpp"
#include "osmesa.hpp"

namespace lsys::render {
namespace {

using namespace detail;

constexpr int kMaxSize = 16384;
constexpr std::array<float, 3> kSky{0.46f, 0.47f, 0.50f};     // ambient from straight above
constexpr std::array<float, 3> kGround{0.20f, 0.19f, 0.18f};  // ambient from straight below
constexpr float kDiffuse = 0.58f;                             // directional light strength
constexpr std::array<float, 3> kDefaultAlbedo{0.72f, 0.72f, 0.72f};
// Points without colours: dark olive, or a light one on dark backgrounds.
constexpr std::array<float, 3> kDefaultPointColor{0.27f, 0.33f, 0.12f};
constexpr std::array<float, 3> kDefaultPointColorOnDark{0.62f, 0.72f, 0.36f};

void check_size(const Options& o) {
  if (o.width <= 0 || o.height <= 0 || o.width > kMaxSize || o.height > kMaxSize)
    throw RenderError(
        fmt::format("image size {}x{} is outside 1..{}", o.width, o.height, kMaxSize));
  if (o.supersample < 1) throw RenderError(fmt::format("supersample {} is below 1", o.supersample));
  for (float v : o.background)
    if (!(v >= 0 && v <= 1)) throw RenderError("the background colour must be in [0, 1]");
}

std::uint8_t to_byte(float v) {
  return static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
}

// One OSMesa context with its colour buffer, alive for one render call.
class Context {
 public:
  const Gl gl;  // first: the functions below call it

  explicit Context(const Options& o) {
    ctx_ = gl.OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!ctx_) throw RenderError("cannot create an OSMesa context");
    // A 1x1 buffer first, to ask the limits.
    buffer_.assign(4, 0);
    if (!gl.OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      gl.OSMesaDestroyContext(ctx_);
      throw RenderError("cannot bind an OSMesa buffer");
    }
    GLint dims[2] = {0, 0};
    gl.glGetIntegerv(GL_MAX_VIEWPORT_DIMS, dims);
    GLint max_w = 0, max_h = 0;
    gl.OSMesaGetIntegerv(OSMESA_MAX_WIDTH, &max_w);
    gl.OSMesaGetIntegerv(OSMESA_MAX_HEIGHT, &max_h);
    max_w = std::min(max_w > 0 ? max_w : kMaxSize, dims[0] > 0 ? dims[0] : kMaxSize);
    max_h = std::min(max_h > 0 ? max_h : kMaxSize, dims[1] > 0 ? dims[1] : kMaxSize);
    if (o.width > max_w || o.height > max_h) {
      release();
      throw RenderError(fmt::format("image size {}x{} exceeds the renderer's maximum {}x{}",
                                    o.width, o.height, max_w, max_h));
    }
    ss_ = std::max(1, std::min({o.supersample, max_w / o.width, max_h / o.height}));
    width_ = o.width * ss_;
    height_ = o.height * ss_;
    try {
      buffer_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_) * 4, 0);
    } catch (const std::bad_alloc&) {
      release();
      throw RenderError(fmt::format("not enough memory for a {}x{} buffer", width_, height_));
    }
    if (!gl.OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, width_, height_)) {
      release();
      throw RenderError("cannot bind an OSMesa buffer");
    }
    gl.glViewport(0, 0, width_, height_);
    gl.glClearColor(o.background[0], o.background[1], o.background[2], 1.0f);
    gl.glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    gl.glEnable(GL_DEPTH_TEST);
    gl.glDepthFunc(GL_LESS);
    gl.glDisable(GL_LIGHTING);
    gl.glDisable(GL_DITHER);
    gl.glShadeModel(GL_SMOOTH);
  }
  ~Context() { release(); }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  int supersample() const { return ss_; }

  void load(const Camera& c) {
    gl.glMatrixMode(GL_PROJECTION);
    gl.glLoadMatrixd(c.projection.data());
    gl.glMatrixMode(GL_MODELVIEW);
    gl.glLoadMatrixd(c.modelview.data());
  }

  // Waits for the drawing and averages each ss x ss block (the buffer's first row is the
  // bottom one).
  Image finish(const Options& o) {
    gl.glFinish();
    GLenum err = gl.glGetError();
    if (err != GL_NO_ERROR) throw RenderError(fmt::format("OpenGL error 0x{:x}", err));
    Image img;
    img.width = o.width;
    img.height = o.height;
    img.rgb.resize(static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height) * 3);
    const std::size_t stride = static_cast<std::size_t>(width_) * 4;
    const std::uint32_t n = static_cast<std::uint32_t>(ss_ * ss_);
    std::vector<std::uint32_t> sums(static_cast<std::size_t>(o.width) * 3);
    for (int y = 0; y < o.height; ++y) {
      std::fill(sums.begin(), sums.end(), 0u);
      for (int j = 0; j < ss_; ++j) {
        const std::uint8_t* row =
            buffer_.data() + static_cast<std::size_t>(height_ - 1 - (y * ss_ + j)) * stride;
        for (int x = 0; x < o.width; ++x) {
          std::uint32_t* s = &sums[static_cast<std::size_t>(x) * 3];
          const std::uint8_t* p = row + static_cast<std::size_t>(x) * ss_ * 4;
          for (int i = 0; i < ss_; ++i, p += 4) s[0] += p[0], s[1] += p[1], s[2] += p[2];
        }
      }
      std::uint8_t* out = img.rgb.data() + static_cast<std::size_t>(y) * o.width * 3;
      for (std::size_t k = 0; k < sums.size(); ++k)
        out[k] = static_cast<std::uint8_t>((sums[k] + n / 2) / n);
    }
    return img;
  }

 private:
  void release() {
    if (ctx_) {
      gl.OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
      gl.OSMesaDestroyContext(ctx_);
      ctx_ = nullptr;
    }
  }

  OSMesaContext ctx_ = nullptr;
  std::vector<std::uint8_t> buffer_;
  int ss_ = 1, width_ = 1, height_ = 1;
};

// An image of the background colour alone.
Image blank(const Options& o) {
  Image img;
  img.width = o.width;
  img.height = o.height;
  img.rgb.resize(static_cast<std::size_t>(o.width) * static_cast<std::size_t>(o.height) * 3);
  for (std::size_t i = 0; i < img.rgb.size(); i += 3)
    for (int k = 0; k < 3; ++k) img.rgb[i + k] = to_byte(o.background[k]);
  return img;
}

// Area-weighted vertex normals, for meshes that come without them.
std::vector<float> vertex_normals(const mesh::Mesh& m) {
  std::vector<double> acc(m.positions.size(), 0.0);
  const float* p = m.positions.data();
  for (std::size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    std::uint32_t i0 = m.indices[t], i1 = m.indices[t + 1], i2 = m.indices[t + 2];
    Vec3 a{p[3 * i0], p[3 * i0 + 1], p[3 * i0 + 2]};
    Vec3 e1{p[3 * i1] - a[0], p[3 * i1 + 1] - a[1], p[3 * i1 + 2] - a[2]};
    Vec3 e2{p[3 * i2] - a[0], p[3 * i2 + 1] - a[1], p[3 * i2 + 2] - a[2]};
    Vec3 n = cross(e1, e2);
    for (std::uint32_t i : {i0, i1, i2})
      for (int k = 0; k < 3; ++k) acc[3 * i + k] += n[k];
  }
  std::vector<float> out(acc.size());
  for (std::size_t i = 0; i < acc.size(); i += 3) {
    Vec3 n = normalized({acc[i], acc[i + 1], acc[i + 2]});
    for (int k = 0; k < 3; ++k) out[i + k] = static_cast<float>(n[k]);
  }
  return out;
}

// colour = albedo * (hemisphere(n.z) + diffuse * max(0, n.l)), for n and for -n.
void light_vertices(const mesh::Mesh& m, const std::vector<float>& normals, const Vec3& light,
                    std::vector<float>& front, std::vector<float>& back) {
  const std::size_t n = m.vertex_count();
  front.resize(3 * n);
  back.resize(3 * n);
  const bool has_colors = m.colors.size() == m.positions.size();
  const float lx = static_cast<float>(light[0]), ly = static_cast<float>(light[1]),
              lz = static_cast<float>(light[2]);
  for (std::size_t i = 0; i < n; ++i) {
    float nx = normals[3 * i], ny = normals[3 * i + 1], nz = normals[3 * i + 2];
    float len = std::sqrt(nx * nx + ny * ny + nz * nz);
    if (len > 0 && std::isfinite(len)) {
      nx /= len, ny /= len, nz /= len;
    } else {
      nx = ny = nz = 0;
    }
    float d = nx * lx + ny * ly + nz * lz;
    float sky_f = 0.5f * (1 + nz), sky_b = 0.5f * (1 - nz);  // back side: normal -n
    float dif_f = kDiffuse * std::max(0.0f, d), dif_b = kDiffuse * std::max(0.0f, -d);
    for (int k = 0; k < 3; ++k) {
      float albedo = has_colors ? std::clamp(m.colors[3 * i + k], 0.0f, 1.0f) : kDefaultAlbedo[k];
      float hemi_f = kGround[k] + (kSky[k] - kGround[k]) * sky_f;
      float hemi_b = kGround[k] + (kSky[k] - kGround[k]) * sky_b;
      front[3 * i + k] = std::min(1.0f, albedo * (hemi_f + dif_f));
      back[3 * i + k] = std::min(1.0f, albedo * (hemi_b + dif_b));
    }
  }
}

void draw_indexed(const Gl& gl, const std::vector<std::uint32_t>& indices) {
  // glDrawElements takes a GLsizei count: draw in chunks that stay far below its range.
  constexpr std::size_t kChunk = std::size_t{3} << 24;
  for (std::size_t first = 0; first < indices.size(); first += kChunk) {
    std::size_t count = std::min(kChunk, indices.size() - first);
    gl.glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(count), GL_UNSIGNED_INT,
                      indices.data() + first);
  }
}

}  // namespace

Image render_mesh(const mesh::Mesh& m, const Options& o) {
  check_size(o);
  if (m.positions.size() % 3 != 0)
    throw RenderError("mesh positions are not a multiple of three floats");
  if (m.indices.size() % 3 != 0) throw RenderError("mesh indices are not a multiple of three");
  if (!m.normals.empty() && m.normals.size() != m.positions.size())
    throw RenderError("mesh normals do not match the positions");
  if (!m.colors.empty() && m.colors.size() != m.positions.size())
    throw RenderError("mesh colours do not match the positions");
  const std::size_t nv = m.vertex_count();
  for (std::size_t t = 0; t < m.indices.size(); ++t)
    if (m.indices[t] >= nv)
      throw RenderError(
          fmt::format("triangle {} refers to vertex {} of {}", t / 3, m.indices[t], nv));

  Bounds b = framed(bounds_of(m.positions, "vertex"), o);
  if (b.empty || m.indices.empty()) return blank(o);
  Camera cam = make_camera(b, o);
  std::vector<float> computed;
  if (m.normals.empty()) computed = vertex_normals(m);
  const std::vector<float>& normals = m.normals.empty() ? computed : m.normals;
  std::vector<float> front, back;
  light_vertices(m, normals, cam.light, front, back);

  Context ctx(o);
  const Gl& gl = ctx.gl;
  ctx.load(cam);
  gl.glEnableClientState(GL_VERTEX_ARRAY);
  gl.glEnableClientState(GL_COLOR_ARRAY);
  gl.glVertexPointer(3, GL_FLOAT, 0, m.positions.data());
  gl.glEnable(GL_CULL_FACE);
  gl.glFrontFace(GL_CCW);
  // Front faces with the front colours, then back faces with the back colours.
  gl.glCullFace(GL_BACK);
  gl.glColorPointer(3, GL_FLOAT, 0, front.data());
  draw_indexed(gl, m.indices);
  gl.glCullFace(GL_FRONT);
  gl.glColorPointer(3, GL_FLOAT, 0, back.data());
  draw_indexed(gl, m.indices);
  Image img = ctx.finish(o);
  gl.glDisableClientState(GL_COLOR_ARRAY);
  gl.glDisableClientState(GL_VERTEX_ARRAY);
  return img;
}

Image render_points(const std::vector<float>& xyz, const std::vector<float>& rgb,
                    const Options& o) {
  check_size(o);
  if (xyz.size() % 3 != 0) throw RenderError("point coordinates are not a multiple of three");
  if (!rgb.empty() && rgb.size() != xyz.size())
    throw RenderError("point colours do not match the points");
  if (!(o.point_size > 0) || !std::isfinite(o.point_size))
    throw RenderError("the point size must be positive");
  Bounds b = framed(bounds_of(xyz, "point"), o);
  if (b.empty) return blank(o);
  Camera cam = make_camera(b, o);
  const float luma = 0.299f * o.background[0] + 0.587f * o.background[1] + 0.114f * o.background[2];
  const auto& fallback = luma < 0.35f ? kDefaultPointColorOnDark : kDefaultPointColor;
  std::vector<float> colors(xyz.size());
  for (std::size_t i = 0; i < xyz.size(); ++i)
    colors[i] = rgb.empty() ? fallback[i % 3] : std::clamp(rgb[i], 0.0f, 1.0f);

  Context ctx(o);
  const Gl& gl = ctx.gl;
  ctx.load(cam);
  GLfloat range[2] = {1, 1};
  gl.glGetFloatv(GL_SMOOTH_POINT_SIZE_RANGE, range);
  float size = o.point_size * static_cast<float>(ctx.supersample());
  gl.glPointSize(std::clamp(size, range[0], std::max(range[0], range[1])));
  // Round dots: smooth points give coverage in alpha; the alpha test keeps the inner disc
  // with a hard edge, so the depth test still works, and supersampling smooths it.
  gl.glEnable(GL_POINT_SMOOTH);
  gl.glEnable(GL_ALPHA_TEST);
  gl.glAlphaFunc(GL_GREATER, 0.5f);
  gl.glEnableClientState(GL_VERTEX_ARRAY);
  gl.glEnableClientState(GL_COLOR_ARRAY);
  const std::size_t n = xyz.size() / 3;
  constexpr std::size_t kChunk = std::size_t{1} << 24;
  for (std::size_t first = 0; first < n; first += kChunk) {
    gl.glVertexPointer(3, GL_FLOAT, 0, xyz.data() + 3 * first);
    gl.glColorPointer(3, GL_FLOAT, 0, colors.data() + 3 * first);
    gl.glDrawArrays(GL_POINTS, 0, static_cast<GLsizei>(std::min(kChunk, n - first)));
  }
  Image img = ctx.finish(o);
  gl.glDisableClientState(GL_COLOR_ARRAY);
  gl.glDisableClientState(GL_VERTEX_ARRAY);
  return img;
}

}  // namespace lsys::render
