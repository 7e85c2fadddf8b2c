#include "grancal/io/png.hpp"

#include <fstream>
#include <gtest/gtest.h>

#include "test_dir.hpp"

namespace grancal::io {
namespace {

TEST(Png, DiscCoversItsAreaOnly) {
  Image img(40, 40);
  fill_disc(img, 20, 20, 10, {255, 0, 0});
  int red = 0;
  for (int y = 0; y < 40; ++y)
    for (int x = 0; x < 40; ++x) red += img.pixel(x, y) == Rgb{255, 0, 0};
  // pixel count of a disc ~ pi r^2 = 314.2; allow the rim's one-pixel quantisation (2 pi r).
  EXPECT_NEAR(red, 314.16, 2 * 3.1416 * 10);
  EXPECT_EQ(img.pixel(20, 20), (Rgb{255, 0, 0}));
  EXPECT_EQ(img.pixel(0, 0), (Rgb{255, 255, 255}));
  fill_disc(img, -100, -100, 5, {0, 0, 0});  // clipped, must not crash
}

TEST(Png, LineAndTextDrawPixels) {
  Image img(60, 20);
  draw_line(img, 0, 10, 59, 10, 1, {0, 0, 0});
  EXPECT_EQ(img.pixel(30, 10), (Rgb{0, 0, 0}));
  EXPECT_EQ(img.pixel(30, 2), (Rgb{255, 255, 255}));
  Image t(60, 20);
  EXPECT_EQ(draw_text(t, 0, 0, "41.5", 1, {0, 0, 0}), text_width("41.5", 1));
  int dark = 0;
  for (int y = 0; y < 20; ++y)
    for (int x = 0; x < 60; ++x) dark += t.pixel(x, y) == Rgb{0, 0, 0};
  EXPECT_GT(dark, 20);
}

TEST(Png, ColourMapEndsAndFileSignature) {
  EXPECT_GT(colour_map(0.0).b, colour_map(0.0).r);  // low values blue
  EXPECT_GT(colour_map(1.0).r, colour_map(1.0).b);  // high values red
  EXPECT_EQ(colour_map(2.0), colour_map(1.0));      // clamped
  testing::TempDir dir("png");
  Image img(7, 5, {10, 20, 30});
  write_png(dir.path() / "a.png", img);
  std::ifstream in(dir.path() / "a.png", std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  EXPECT_EQ(std::string(sig + 1, 3), "PNG");  // \x89 P N G \r \n \x1a \n
  EXPECT_GT(std::filesystem::file_size(dir.path() / "a.png"), 30u);
}

}  // namespace
}  // namespace grancal::io
