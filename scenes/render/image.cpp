// PNG, JPEG, downscaling and the contact sheet.
#include "scenes/render/image.hpp"

#include <png.h>
#include <turbojpeg.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace graspsim::render {
namespace {

void png_append(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::string*>(png_get_io_ptr(png));
  out->append(reinterpret_cast<const char*>(data), length);
}

void png_no_flush(png_structp) {}

// libpng reports errors by longjmp (no exception may cross its C frames): keep the words, jump back
[[noreturn]] void png_fail(png_structp png, png_const_charp message) {
  auto* error = static_cast<char*>(png_get_error_ptr(png));
  std::snprintf(error, 256, "%s", message);
  png_longjmp(png, 1);
}

void png_quiet(png_structp, png_const_charp) {}

// 3 x 5 pixel glyphs for the labels: digits, '.', ' ', 's' (rows top first, 3 bits a row)
constexpr std::array<std::array<std::uint8_t, 5>, 13> kGlyphs = {{
    {7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7}, {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1},
    {7, 4, 7, 1, 7}, {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7}, {7, 5, 7, 1, 7},
    {0, 0, 0, 0, 2}, {0, 0, 0, 0, 0}, {0, 3, 6, 1, 6},
}};

int glyph_of(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c == '.') return 10;
  if (c == 's') return 12;
  return 11;
}

// white text on a dark box, each glyph pixel `scale` pixels wide
void label(Image& image, int x0, int y0, const std::string& text, int scale) {
  const int w = static_cast<int>(text.size()) * 4 * scale + scale, h = 7 * scale;
  for (int y = y0; y < y0 + h && y < image.height; ++y)
    for (int x = x0; x < x0 + w && x < image.width; ++x) {
      std::uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x))];
      for (int c = 0; c < 3; ++c) p[c] = static_cast<std::uint8_t>(p[c] / 4);
    }
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto& g = kGlyphs[static_cast<std::size_t>(glyph_of(text[i]))];
    for (int row = 0; row < 5; ++row)
      for (int col = 0; col < 3; ++col) {
        if (((g[static_cast<std::size_t>(row)] >> (2 - col)) & 1) == 0) continue;
        for (int dy = 0; dy < scale; ++dy)
          for (int dx = 0; dx < scale; ++dx) {
            const int x = x0 + scale + (static_cast<int>(i) * 4 + col) * scale + dx, y = y0 + scale + row * scale + dy;
            if (x >= image.width || y >= image.height) continue;
            std::uint8_t* p = &image.rgb[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x))];
            p[0] = p[1] = p[2] = 255;
          }
      }
  }
}

}  // namespace

namespace {

// Only trivially destructible locals live between setjmp and a longjmp.
bool write_png(const Image& image, std::string& out, char* error) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, error, png_fail, png_quiet);
  if (png == nullptr) return false;
  png_infop info = png_create_info_struct(png);
  if (info == nullptr || setjmp(png_jmpbuf(png)) != 0) {
    png_destroy_write_struct(&png, info != nullptr ? &info : nullptr);
    return false;
  }
  png_set_write_fn(png, &out, png_append, png_no_flush);
  // speed over size: frames are many, and a fast zlib level keeps encoding near drawing time
  png_set_compression_level(png, 2);
  png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_SUB);
  png_set_IHDR(png, info, static_cast<png_uint_32>(image.width), static_cast<png_uint_32>(image.height), 8, PNG_COLOR_TYPE_RGB,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  for (int y = 0; y < image.height; ++y)
    png_write_row(png, image.rgb.data() + static_cast<std::size_t>(y) * static_cast<std::size_t>(image.width) * 3);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return true;
}

}  // namespace

std::string encode_png(const Image& image) {
  std::string out;
  out.reserve(image.rgb.size() / 2);
  char error[256] = "libpng could not start";
  if (!write_png(image, out, error)) throw RenderError(std::string("PNG encoding failed: ") + error);
  return out;
}

std::string encode_jpeg(const Image& image, int quality) {
  tjhandle tj = tjInitCompress();
  if (tj == nullptr) throw RenderError("JPEG encoding failed: libjpeg-turbo could not start");
  unsigned char* buffer = nullptr;
  unsigned long size = 0;
  const int rc = tjCompress2(tj, image.rgb.data(), image.width, 0, image.height, TJPF_RGB, &buffer, &size, TJSAMP_420, quality,
                             TJFLAG_ACCURATEDCT);
  std::string out;
  if (rc == 0) out.assign(reinterpret_cast<const char*>(buffer), size);
  const std::string why = rc == 0 ? "" : tjGetErrorStr2(tj);
  tjFree(buffer);
  tjDestroy(tj);
  if (rc != 0) throw RenderError("JPEG encoding failed: " + why);
  return out;
}

Image downscale(const Image& image, int factor) {
  Image out;
  out.width = image.width / factor;
  out.height = image.height / factor;
  out.rgb.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 3);
  const auto W = static_cast<std::size_t>(image.width);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        unsigned sum = 0;
        for (int dy = 0; dy < factor; ++dy)
          for (int dx = 0; dx < factor; ++dx)
            sum += image.rgb[3 * (static_cast<std::size_t>(y * factor + dy) * W + static_cast<std::size_t>(x * factor + dx)) +
                             static_cast<std::size_t>(c)];
        const unsigned n = static_cast<unsigned>(factor * factor);
        out.rgb[3 * (static_cast<std::size_t>(y) * static_cast<std::size_t>(out.width) + static_cast<std::size_t>(x)) +
                static_cast<std::size_t>(c)] = static_cast<std::uint8_t>((sum + n / 2) / n);
      }
  return out;
}

Image contact_sheet(const std::vector<SheetCell>& cells, int columns) {
  Image sheet;
  if (cells.empty()) return sheet;
  constexpr int kMargin = 4;
  const int cw = cells.front().image.width, ch = cells.front().image.height;
  const int rows = (static_cast<int>(cells.size()) + columns - 1) / columns;
  sheet.width = columns * (cw + kMargin) + kMargin;
  sheet.height = rows * (ch + kMargin) + kMargin;
  sheet.rgb.assign(static_cast<std::size_t>(sheet.width) * static_cast<std::size_t>(sheet.height) * 3, 40);
  for (std::size_t i = 0; i < cells.size(); ++i) {
    const Image& cell = cells[i].image;
    if (cell.width != cw || cell.height != ch) throw RenderError("contact sheet: every cell must have the first one's size");
    const int x0 = kMargin + static_cast<int>(i % static_cast<std::size_t>(columns)) * (cw + kMargin);
    const int y0 = kMargin + static_cast<int>(i / static_cast<std::size_t>(columns)) * (ch + kMargin);
    for (int y = 0; y < ch; ++y)
      std::memcpy(&sheet.rgb[3 * (static_cast<std::size_t>(y0 + y) * static_cast<std::size_t>(sheet.width) + static_cast<std::size_t>(x0))],
                  &cell.rgb[3 * static_cast<std::size_t>(y) * static_cast<std::size_t>(cw)], 3 * static_cast<std::size_t>(cw));
    char text[32];
    std::snprintf(text, sizeof text, "%.3f s", cells[i].time_s);
    label(sheet, x0 + 2, y0 + 2, text, 2);
  }
  return sheet;
}

}  // namespace graspsim::render
