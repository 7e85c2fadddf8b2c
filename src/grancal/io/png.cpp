#include "grancal/io/png.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <png.h>
#include <csetjmp>
#include <cstring>

#include "grancal/core/atomic_file.hpp"
#include "grancal/core/error.hpp"

namespace grancal::io {

Image::Image(int width, int height, Rgb background) : width_(width), height_(height) {
  if (width <= 0 || height <= 0) throw ParameterError("image size", "width and height must be > 0");
  rgb_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  for (std::size_t i = 0; i < rgb_.size(); i += 3) {
    rgb_[i] = background.r;
    rgb_[i + 1] = background.g;
    rgb_[i + 2] = background.b;
  }
}

Rgb Image::pixel(int x, int y) const {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return {};
  const std::size_t k = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) * 3;
  return {rgb_[k], rgb_[k + 1], rgb_[k + 2]};
}

void Image::set_pixel(int x, int y, Rgb c) {
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return;
  const std::size_t k = (static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)) * 3;
  rgb_[k] = c.r;
  rgb_[k + 1] = c.g;
  rgb_[k + 2] = c.b;
}

void fill_rect(Image& img, int x0, int y0, int x1, int y1, Rgb c) {
  for (int y = std::max(0, y0); y <= std::min(img.height() - 1, y1); ++y) {
    for (int x = std::max(0, x0); x <= std::min(img.width() - 1, x1); ++x) img.set_pixel(x, y, c);
  }
}

namespace {
int floor_int(double v) { return static_cast<int>(std::floor(v)); }
int ceil_int(double v) { return static_cast<int>(std::ceil(v)); }
}  // namespace

void fill_disc(Image& img, double cx, double cy, double radius, Rgb c) {
  const double r2 = radius * radius;
  for (int y = floor_int(cy - radius); y <= ceil_int(cy + radius); ++y) {
    for (int x = floor_int(cx - radius); x <= ceil_int(cx + radius); ++x) {
      const double dx = x + 0.5 - cx, dy = y + 0.5 - cy;
      if (dx * dx + dy * dy <= r2) img.set_pixel(x, y, c);
    }
  }
  if (radius < 0.7) img.set_pixel(floor_int(cx), floor_int(cy), c);  // never vanish
}

void draw_circle(Image& img, double cx, double cy, double radius, double thickness, Rgb c) {
  const double lo = radius - thickness / 2, hi = radius + thickness / 2;
  for (int y = floor_int(cy - hi); y <= ceil_int(cy + hi); ++y) {
    for (int x = floor_int(cx - hi); x <= ceil_int(cx + hi); ++x) {
      const double d = std::hypot(x + 0.5 - cx, y + 0.5 - cy);
      if (d >= lo && d <= hi) img.set_pixel(x, y, c);
    }
  }
}

void draw_line(Image& img, double x0, double y0, double x1, double y1, double thickness, Rgb c) {
  const double length = std::hypot(x1 - x0, y1 - y0);
  const int steps = std::max(1, ceil_int(length * 2));
  for (int k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    fill_disc(img, x0 + t * (x1 - x0), y0 + t * (y1 - y0), thickness / 2, c);
  }
}

namespace {

// 5x7 glyphs, one byte per row, bit 4 = leftmost column.
using Glyph = std::array<std::uint8_t, 7>;

// The HD44780-style 5x7 font: digits, both cases of the Latin letters and the punctuation
// the figures' labels use.
struct Font {
  std::array<Glyph, 128> glyphs{};
  std::array<bool, 128> known{};
  void add(char ch, Glyph g) {
    glyphs[static_cast<unsigned char>(ch)] = g;
    known[static_cast<unsigned char>(ch)] = true;
  }
};

const Font& font() {
  static const Font f = [] {
    Font t;
    const Glyph digits[10] = {
        {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}, {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E},
        {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}, {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E},
        {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}, {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E},
        {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}, {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08},
        {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}, {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}};
    for (int k = 0; k < 10; ++k) t.add(static_cast<char>('0' + k), digits[k]);
    const Glyph upper[26] = {
        {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}, {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E},
        {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}, {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C},
        {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}, {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10},
        {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}, {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11},
        {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}, {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C},
        {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}, {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F},
        {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}, {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11},
        {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}, {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10},
        {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}, {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11},
        {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}, {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04},
        {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}, {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04},
        {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}, {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11},
        {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}, {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}};
    const Glyph lower[26] = {
        {0, 0, 0x0E, 0x01, 0x0F, 0x11, 0x0F},       {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x1E},
        {0, 0, 0x0E, 0x10, 0x10, 0x11, 0x0E},       {0x01, 0x01, 0x0D, 0x13, 0x11, 0x11, 0x0F},
        {0, 0, 0x0E, 0x11, 0x1F, 0x10, 0x0E},       {0x06, 0x09, 0x08, 0x1C, 0x08, 0x08, 0x08},
        {0, 0x0F, 0x11, 0x11, 0x0F, 0x01, 0x0E},    {0x10, 0x10, 0x16, 0x19, 0x11, 0x11, 0x11},
        {0x04, 0, 0x0C, 0x04, 0x04, 0x04, 0x0E},    {0x02, 0, 0x06, 0x02, 0x02, 0x12, 0x0C},
        {0x10, 0x10, 0x12, 0x14, 0x18, 0x14, 0x12}, {0x0C, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E},
        {0, 0, 0x1A, 0x15, 0x15, 0x11, 0x11},       {0, 0, 0x16, 0x19, 0x11, 0x11, 0x11},
        {0, 0, 0x0E, 0x11, 0x11, 0x11, 0x0E},       {0, 0, 0x1E, 0x11, 0x1E, 0x10, 0x10},
        {0, 0, 0x0D, 0x13, 0x0F, 0x01, 0x01},       {0, 0, 0x16, 0x19, 0x10, 0x10, 0x10},
        {0, 0, 0x0E, 0x10, 0x0E, 0x01, 0x1E},       {0x08, 0x08, 0x1C, 0x08, 0x08, 0x09, 0x06},
        {0, 0, 0x11, 0x11, 0x11, 0x13, 0x0D},       {0, 0, 0x11, 0x11, 0x11, 0x0A, 0x04},
        {0, 0, 0x11, 0x11, 0x15, 0x15, 0x0A},       {0, 0, 0x11, 0x0A, 0x04, 0x0A, 0x11},
        {0, 0, 0x11, 0x11, 0x0F, 0x01, 0x0E},       {0, 0, 0x1F, 0x02, 0x04, 0x08, 0x1F}};
    for (int k = 0; k < 26; ++k) {
      t.add(static_cast<char>('A' + k), upper[k]);
      t.add(static_cast<char>('a' + k), lower[k]);
    }
    t.add('.', {0, 0, 0, 0, 0, 0x0C, 0x0C});
    t.add(',', {0, 0, 0, 0, 0x0C, 0x04, 0x08});
    t.add(':', {0, 0x0C, 0x0C, 0, 0x0C, 0x0C, 0});
    t.add(';', {0, 0x0C, 0x0C, 0, 0x0C, 0x04, 0x08});
    t.add('-', {0, 0, 0, 0x1F, 0, 0, 0});
    t.add('+', {0, 0x04, 0x04, 0x1F, 0x04, 0x04, 0});
    t.add('/', {0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10});
    t.add('(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02});
    t.add(')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08});
    t.add('=', {0, 0, 0x1F, 0, 0x1F, 0, 0});
    t.add('%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03});
    t.add('_', {0, 0, 0, 0, 0, 0, 0x1F});
    t.add('<', {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02});
    t.add('>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08});
    t.add('|', {0x04, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04});
    t.add('\'', {0x04, 0x04, 0x08, 0, 0, 0, 0});
    t.add(degree_sign, {0x0C, 0x12, 0x12, 0x0C, 0, 0, 0});
    t.add(plus_minus_sign, {0x04, 0x04, 0x1F, 0x04, 0x04, 0, 0x1F});
    return t;
  }();
  return f;
}

const Glyph* glyph(char ch) {
  const auto k = static_cast<unsigned char>(ch);
  return k < 128 && font().known[k] ? &font().glyphs[k] : nullptr;
}

}  // namespace

int text_width(std::string_view text, int scale) { return static_cast<int>(text.size()) * 6 * scale; }

int draw_text(Image& img, int x, int y, std::string_view text, int scale, Rgb c) {
  int cursor = x;
  for (char ch : text) {
    if (const Glyph* g = glyph(ch)) {
      for (int row = 0; row < 7; ++row) {
        for (int col = 0; col < 5; ++col) {
          if (((*g)[static_cast<std::size_t>(row)] >> (4 - col)) & 1) {
            fill_rect(img, cursor + col * scale, y + row * scale, cursor + (col + 1) * scale - 1, y + (row + 1) * scale - 1, c);
          }
        }
      }
    }
    cursor += 6 * scale;
  }
  return cursor - x;
}

Rgb colour_map(double t) {
  // Piecewise-linear through blue, cyan, green, yellow, red.
  static const std::array<std::array<double, 3>, 5> stops = {
      {{0.19, 0.19, 0.75}, {0.10, 0.70, 0.90}, {0.20, 0.75, 0.30}, {0.95, 0.85, 0.15}, {0.85, 0.15, 0.10}}};
  if (!std::isfinite(t)) t = 0;
  t = std::clamp(t, 0.0, 1.0) * 4.0;
  const auto k = std::min<std::size_t>(3, static_cast<std::size_t>(t));
  const double f = t - static_cast<double>(k);
  auto channel = [&](std::size_t i) {
    return static_cast<std::uint8_t>(std::lround(255.0 * ((1 - f) * stops[k][i] + f * stops[k + 1][i])));
  };
  return {channel(0), channel(1), channel(2)};
}

namespace {

void png_write_to_stream(png_structp png, png_bytep data, png_size_t length) {
  auto* out = static_cast<std::ostream*>(png_get_io_ptr(png));
  out->write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(length));
}
void png_flush_stream(png_structp png) { static_cast<std::ostream*>(png_get_io_ptr(png))->flush(); }
void png_warning_handler(png_structp, png_const_charp) {}

// libpng is C: errors come back through longjmp to the setjmp in encode_rows, whose frame
// holds only trivially destructible state; C++ exceptions are thrown only after it returns.
bool encode_rows(png_structp png, png_infop info, std::ostream* out, const Image& img, std::uint8_t* row) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_write_fn(png, out, png_write_to_stream, png_flush_stream);
  png_set_IHDR(png, info, static_cast<png_uint_32>(img.width()), static_cast<png_uint_32>(img.height()), 8,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  png_write_info(png, info);
  const std::size_t stride = static_cast<std::size_t>(img.width()) * 3;
  for (int y = 0; y < img.height(); ++y) {
    std::memcpy(row, img.rgb().data() + static_cast<std::size_t>(y) * stride, stride);
    png_write_row(png, row);
  }
  png_write_end(png, nullptr);
  return true;
}

void encode_png(std::ostream& out, const Image& img) {
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, png_warning_handler);
  if (png == nullptr) throw Error("libpng: cannot create a write struct");
  png_infop info = png_create_info_struct(png);
  if (info == nullptr) {
    png_destroy_write_struct(&png, nullptr);
    throw Error("libpng: cannot create an info struct");
  }
  std::vector<std::uint8_t> row(static_cast<std::size_t>(img.width()) * 3);
  const bool ok = encode_rows(png, info, &out, img, row.data());
  png_destroy_write_struct(&png, &info);
  if (!ok) throw Error("libpng failed to encode the image");
}

}  // namespace

void write_png(const std::filesystem::path& path, const Image& img) {
  write_file_atomically(path, [&](std::ostream& out) { encode_png(out, img); });
}

}  // namespace grancal::io
