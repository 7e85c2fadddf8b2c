#include "grancal/analysis/angle_plot.hpp"

#include <gtest/gtest.h>
#include <vector>

#include "grancal/core/error.hpp"

namespace grancal::analysis {
namespace {

TEST(AnglePlot, TickSteps) {
  EXPECT_DOUBLE_EQ(tick_step(0, 10, 5), 2.0);
  EXPECT_DOUBLE_EQ(tick_step(30, 50, 5), 5.0);
  EXPECT_DOUBLE_EQ(tick_step(0, 2, 8), 0.5);  // 0.25 rounds up to 0.5
  EXPECT_DOUBLE_EQ(tick_step(0, 0.3, 3), 0.1);
}

// The window is shaded from from_s to to_s; left of it the background stays white.
TEST(AnglePlot, WindowIsShadedWhereTheHeadlineSaysAndNowhereElse) {
  std::vector<double> t, x;
  for (int i = 0; i <= 100; ++i) {
    t.push_back(0.01 * i);
    x.push_back(i < 40 ? i : 40.0 + (i % 2));
  }
  const HeadlineAngle h = headline_angle(t, x);
  ASSERT_GE(h.from_s, 0.39);
  AnglePlotSettings cfg;
  const io::Image img = render_angle_plot(t, x, h, cfg);
  EXPECT_EQ(img.width(), 900);
  EXPECT_EQ(img.height(), 500);
  // scan a row near the bottom of the plot area (below the series) for the window colour
  const int row = img.height() - 4 * 10 - 3;
  int first_shaded = -1, last_shaded = -1;
  for (int px = 0; px < img.width(); ++px) {
    const io::Rgb c = img.pixel(px, row);
    if (c == io::Rgb{218, 232, 250}) {
      if (first_shaded < 0) first_shaded = px;
      last_shaded = px;
    }
  }
  ASSERT_GE(first_shaded, 0);
  const int left = 11 * 6, right = 900 - 30;
  const double t0 = 0.0, t1 = 1.0;
  EXPECT_NEAR(first_shaded, left + (h.from_s - t0) / (t1 - t0) * (right - left), 2.0);
  EXPECT_NEAR(last_shaded, left + (h.to_s - t0) / (t1 - t0) * (right - left), 2.0);
  EXPECT_THROW(render_angle_plot(std::vector<double>{}, std::vector<double>{}, h), Error);
}

}  // namespace
}  // namespace grancal::analysis
