// Composing images into strips and sheets with labels, and PNG files through libpng.
// libpng reports errors by longjmp: the functions that call it keep only plain locals between
// setjmp and the libpng calls, and the images they fill live in their callers.
#include <png.h>

#include <algorithm>
#include <cerrno>
#include <csetjmp>
#include <cstdio>
#include <cstring>

#include <fmt/format.h>

#include "font.hpp"
#include "lsys/core/files.hpp"
#include "lsys/render/render.hpp"

namespace lsys::render {
namespace {

constexpr int kLabelScale = 2;
constexpr int kLabelPad = 4;  // pixels above and below the text
static_assert(kLabelHeight == font::kGlyphHeight * kLabelScale + 2 * kLabelPad);

void check_image(const Image& img, std::size_t index) {
  if (img.width <= 0 || img.height <= 0 ||
      img.rgb.size() != static_cast<std::size_t>(img.width) * img.height * 3)
    throw RenderError(fmt::format("image {} is malformed ({}x{} with {} bytes)", index, img.width,
                                  img.height, img.rgb.size()));
}

void check_inputs(const std::vector<Image>& images, const std::vector<std::string>& labels) {
  if (images.empty()) throw RenderError("no images to compose");
  if (!labels.empty() && labels.size() != images.size())
    throw RenderError(fmt::format("{} labels for {} images", labels.size(), images.size()));
  for (std::size_t i = 0; i < images.size(); ++i) check_image(images[i], i);
}

std::array<std::uint8_t, 3> to_bytes(const std::array<float, 3>& c) {
  std::array<std::uint8_t, 3> b{};
  for (int k = 0; k < 3; ++k) {
    if (!(c[k] >= 0 && c[k] <= 1)) throw RenderError("the background colour must be in [0, 1]");
    b[k] = static_cast<std::uint8_t>(c[k] * 255.0f + 0.5f);
  }
  return b;
}

std::array<float, 3> corner_color(const std::vector<Image>& images) {
  if (images.empty() || images[0].rgb.size() < 3) return {1, 1, 1};
  const std::uint8_t* p = images[0].rgb.data();
  return {p[0] / 255.0f, p[1] / 255.0f, p[2] / 255.0f};
}

// Dark text on light backgrounds, light text on dark ones (Rec. 601 luma).
std::array<std::uint8_t, 3> text_color(const std::array<std::uint8_t, 3>& bg) {
  double luma = 0.299 * bg[0] + 0.587 * bg[1] + 0.114 * bg[2];
  return luma >= 128 ? std::array<std::uint8_t, 3>{25, 25, 25}
                     : std::array<std::uint8_t, 3>{235, 235, 235};
}

Image filled(int width, int height, const std::array<std::uint8_t, 3>& bg) {
  Image img;
  img.width = width;
  img.height = height;
  img.rgb.resize(static_cast<std::size_t>(width) * height * 3);
  for (std::size_t i = 0; i < img.rgb.size(); i += 3)
    img.rgb[i] = bg[0], img.rgb[i + 1] = bg[1], img.rgb[i + 2] = bg[2];
  return img;
}

void blit(Image& dst, const Image& src, int x, int y) {
  for (int row = 0; row < src.height; ++row) {
    std::memcpy(dst.rgb.data() + (static_cast<std::size_t>(y + row) * dst.width + x) * 3,
                src.rgb.data() + static_cast<std::size_t>(row) * src.width * 3,
                static_cast<std::size_t>(src.width) * 3);
  }
}

// A label centred over the columns [x, x + width); left-aligned and clipped when too long.
void draw_label(Image& dst, const std::string& text, int x, int y, int width,
                const std::array<std::uint8_t, 3>& color) {
  int tw = font::text_width(text, kLabelScale);
  int tx = tw <= width ? x + (width - tw) / 2 : x + kLabelPad;
  font::draw_text(dst, text, tx, y + kLabelPad, kLabelScale, color, x, x + width);
}

// Cells of cell_w x cell_h (label strip included), images centred in them.
Image compose(const std::vector<Image>& images, const std::vector<std::string>& labels, int columns,
              int cell_w, int cell_h, int label_h, const std::array<std::uint8_t, 3>& bg,
              const std::vector<int>& cell_widths) {
  const int n = static_cast<int>(images.size());
  const int rows = (n + columns - 1) / columns;
  long long total_w = 0;
  if (cell_widths.empty()) {
    total_w = static_cast<long long>(cell_w) * columns;
  } else {
    for (int w : cell_widths) total_w += w;
  }
  long long total_h = static_cast<long long>(cell_h) * rows;
  if (total_w > 1 << 20 || total_h > 1 << 20 || total_w * total_h > (1ll << 31))
    throw RenderError(fmt::format("a composed image of {}x{} is too large", total_w, total_h));
  Image out = filled(static_cast<int>(total_w), static_cast<int>(total_h), bg);
  const auto ink = text_color(bg);
  int x = 0;
  for (int i = 0; i < n; ++i) {
    int col = i % columns, row = i / columns;
    if (col == 0) x = 0;
    int w = cell_widths.empty() ? cell_w : cell_widths[i];
    int y = row * cell_h;
    const Image& img = images[i];
    blit(out, img, x + (w - img.width) / 2, y + label_h + (cell_h - label_h - img.height) / 2);
    if (label_h > 0 && !labels.empty()) draw_label(out, labels[i], x, y, w, ink);
    x += w;
  }
  return out;
}

// ---- PNG ----

struct PngErrors {
  char message[256] = {0};
};

void on_png_error(png_structp png, png_const_charp message) {
  auto* e = static_cast<PngErrors*>(png_get_error_ptr(png));
  if (e) std::snprintf(e->message, sizeof e->message, "%s", message);
  png_longjmp(png, 1);
}
void on_png_warning(png_structp, png_const_charp) {}

// Returns false with errors->message set on failure.
bool write_png_stream(std::FILE* f, const Image& image, PngErrors* errors) {
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, errors, on_png_error, on_png_warning);
  if (!png) {
    std::snprintf(errors->message, sizeof errors->message, "cannot initialize libpng");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_write_struct(&png, nullptr);
    std::snprintf(errors->message, sizeof errors->message, "cannot initialize libpng");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_write_struct(&png, &info);
    return false;
  }
  png_init_io(png, f);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width),
               static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_set_compression_level(png, 6);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, image.rgb.data() + static_cast<std::size_t>(y) * image.width * 3);
  png_write_end(png, info);
  png_destroy_write_struct(&png, &info);
  return true;
}

// Fills `out` (owned by the caller, so a longjmp skips no destructor); false on failure.
bool read_png_stream(std::FILE* f, Image& out, PngErrors* errors) {
  png_structp png =
      png_create_read_struct(PNG_LIBPNG_VER_STRING, errors, on_png_error, on_png_warning);
  if (!png) {
    std::snprintf(errors->message, sizeof errors->message, "cannot initialize libpng");
    return false;
  }
  png_infop info = png_create_info_struct(png);
  if (!info) {
    png_destroy_read_struct(&png, nullptr, nullptr);
    std::snprintf(errors->message, sizeof errors->message, "cannot initialize libpng");
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  png_init_io(png, f);
  png_read_info(png, info);
  png_uint_32 width = png_get_image_width(png, info), height = png_get_image_height(png, info);
  int color_type = png_get_color_type(png, info);
  int bit_depth = png_get_bit_depth(png, info);
  if (bit_depth == 16) png_set_strip_16(png);
  if (color_type == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color_type == PNG_COLOR_TYPE_GRAY && bit_depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (color_type == PNG_COLOR_TYPE_GRAY || color_type == PNG_COLOR_TYPE_GRAY_ALPHA)
    png_set_gray_to_rgb(png);
  png_set_strip_alpha(png);
  int passes = png_set_interlace_handling(png);
  png_read_update_info(png, info);
  if (width == 0 || height == 0 || width > (1u << 20) || height > (1u << 20) ||
      png_get_rowbytes(png, info) != static_cast<std::size_t>(width) * 3 ||
      static_cast<unsigned long long>(width) * height > (1ull << 30)) {
    std::snprintf(errors->message, sizeof errors->message, "unsupported image layout");
    png_destroy_read_struct(&png, &info, nullptr);
    return false;
  }
  out.width = static_cast<int>(width);
  out.height = static_cast<int>(height);
  out.rgb.assign(static_cast<std::size_t>(width) * height * 3, 0);
  for (int pass = 0; pass < passes; ++pass)
    for (png_uint_32 y = 0; y < height; ++y)
      png_read_row(png, out.rgb.data() + static_cast<std::size_t>(y) * width * 3, nullptr);
  png_read_end(png, nullptr);
  png_destroy_read_struct(&png, &info, nullptr);
  return true;
}

}  // namespace

Image side_by_side(const std::vector<Image>& images, const std::vector<std::string>& labels,
                   const std::array<float, 3>& background) {
  check_inputs(images, labels);
  auto bg = to_bytes(background);
  bool any_label =
      std::any_of(labels.begin(), labels.end(), [](const std::string& l) { return !l.empty(); });
  int label_h = any_label ? kLabelHeight : 0;
  int tallest = 0;
  std::vector<int> widths;
  for (const Image& img : images) {
    tallest = std::max(tallest, img.height);
    widths.push_back(img.width);
  }
  return compose(images, labels, static_cast<int>(images.size()), 0, tallest + label_h, label_h, bg,
                 widths);
}

Image side_by_side(const std::vector<Image>& images, const std::vector<std::string>& labels) {
  return side_by_side(images, labels, corner_color(images));
}

Image contact_sheet(const std::vector<Image>& images, const std::vector<std::string>& labels,
                    int columns, const std::array<float, 3>& background) {
  check_inputs(images, labels);
  if (columns <= 0) throw RenderError(fmt::format("{} columns for a contact sheet", columns));
  auto bg = to_bytes(background);
  columns = std::min(columns, static_cast<int>(images.size()));
  int cell_w = 0, cell_h = 0;
  for (const Image& img : images) {
    cell_w = std::max(cell_w, img.width);
    cell_h = std::max(cell_h, img.height);
  }
  return compose(images, labels, columns, cell_w, cell_h + kLabelHeight, kLabelHeight, bg, {});
}

Image contact_sheet(const std::vector<Image>& images, const std::vector<std::string>& labels,
                    int columns) {
  return contact_sheet(images, labels, columns, corner_color(images));
}

void write_png(const Image& image, const std::string& path) {
  check_image(image, 0);
  core::write_atomically(path, [&](std::FILE* f) {
    PngErrors errors;
    if (!write_png_stream(f, image, &errors)) {
      throw core::IoError(fmt::format("cannot write '{}': {}", path, errors.message));
    }
  });
}

Image read_png(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) throw RenderError(fmt::format("cannot read '{}': {}", path, std::strerror(errno)));
  unsigned char signature[8] = {0};
  bool is_png = std::fread(signature, 1, 8, f) == 8 && png_sig_cmp(signature, 0, 8) == 0;
  if (!is_png) {
    std::fclose(f);
    throw RenderError(fmt::format("'{}' is not a PNG file", path));
  }
  std::rewind(f);
  Image out;
  PngErrors errors;
  bool ok = read_png_stream(f, out, &errors);
  std::fclose(f);
  if (!ok) throw RenderError(fmt::format("cannot read '{}': {}", path, errors.message));
  return out;
}

}  // namespace lsys::render
