#pragma once
// A small RGB raster with the drawing primitives the drum images need, and a PNG writer
// (libpng, written through grancal::write_file_atomically). Coordinates are pixels with
// (0, 0) at the top left; drawing outside the image is clipped.
#include <cstdint>
#include <filesystem>
#include <string_view>
#include <vector>

namespace grancal::io {

struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
  friend bool operator==(const Rgb&, const Rgb&) = default;
};

class Image {
 public:
  Image(int width, int height, Rgb background = {255, 255, 255});
  int width() const { return width_; }
  int height() const { return height_; }
  Rgb pixel(int x, int y) const;
  void set_pixel(int x, int y, Rgb c);  // ignored outside the image
  const std::vector<std::uint8_t>& rgb() const { return rgb_; }

 private:
  int width_, height_;
  std::vector<std::uint8_t> rgb_;  // row-major, 3 bytes per pixel
};

void fill_rect(Image& img, int x0, int y0, int x1, int y1, Rgb c);  // inclusive corners
void fill_disc(Image& img, double cx, double cy, double radius, Rgb c);
void draw_circle(Image& img, double cx, double cy, double radius, double thickness, Rgb c);
void draw_line(Image& img, double x0, double y0, double x1, double y1, double thickness, Rgb c);

// Text in a built-in 5x7 font, `scale` pixels per font dot. Knows the digits, the Latin
// letters, ". , : ; - + / ( ) = % _ < > | '" and degree_sign / plus_minus_sign; other
// characters draw as a blank. Returns the width drawn in pixels.
int draw_text(Image& img, int x, int y, std::string_view text, int scale, Rgb c);
int text_width(std::string_view text, int scale);
constexpr char degree_sign = '\x7f';      // draws a small circle
constexpr char plus_minus_sign = '\x7e';  // draws +- as one sign (ASCII '~' is not in the font)

// A perceptually ordered colour map (blue - cyan - green - yellow - red) for t in [0, 1].
Rgb colour_map(double t);

void write_png(const std::filesystem::path& path, const Image& img);

}  // namespace grancal::io
