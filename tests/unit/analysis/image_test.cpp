#include "grancal/analysis/image.hpp"

#include <gtest/gtest.h>

#include "synthetic_bed.hpp"

namespace grancal::analysis {
namespace {

TEST(Image, CrossSectionShowsBedBelowAndEmptyDrumAbove) {
  testing::BedSpec spec;
  spec.surface = testing::inclined_surface(0, spec.drum_radius);
  io::Snapshot bed = testing::make_bed(spec);
  for (std::size_t i = 0; i < bed.size(); ++i) bed.velocity[i] = {0.01 * static_cast<double>(i % 10), 0, 0};
  const DrumFrame frame(testing::geometry_of(spec));
  const AngleMeasurement a = measure_angle(measure_free_surface(bed, frame), frame.radius());
  ImageSettings cfg;
  cfg.size_px = 200;
  const io::Image img = render_cross_section(bed, frame, &a, cfg);
  EXPECT_EQ(img.height(), 240);             // size + 2 margins of size/10
  EXPECT_EQ(img.width(), 240 + 200 / 6);    // + colour bar
  const int cx = 120, cy = 120;
  const io::Rgb empty{245, 245, 245};
  EXPECT_EQ(img.pixel(cx, cy - 60), empty);  // upper half of the drum: no particles
  EXPECT_NE(img.pixel(cx, cy + 60), empty);  // lower part: bed
  ImageSettings type_cfg;
  type_cfg.size_px = 200;
  type_cfg.colour_by = ColourBy::type;
  io::Image by_type = render_cross_section(bed, frame, nullptr, type_cfg);
  EXPECT_EQ(by_type.width(), 240);  // no colour bar
}

int dark_pixels(const io::Image& img, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += img.pixel(x, y).r < 100 && img.pixel(x, y).g < 100 ? 1 : 0;
  return n;
}

// The margins carry the labels: title and time (top), the angle line (bottom, with the
// scale bar above it), the type legend at the top right when coloured by type.
TEST(Image, LabelsScaleBarAndLegendAreDrawn) {
  testing::BedSpec spec;
  spec.surface = testing::inclined_surface(30, spec.drum_radius);
  io::Snapshot bed = testing::make_bed(spec);
  const DrumFrame frame(testing::geometry_of(spec));
  const AngleMeasurement a = measure_angle(measure_free_surface(bed, frame), frame.radius());
  ImageSettings cfg;
  cfg.colour_by = ColourBy::type;
  const io::Image bare = render_cross_section(bed, frame, &a, cfg);
  cfg.labels.title = "quick-drum";
  cfg.labels.rpm = 30;
  cfg.labels.rotation_sense = 1;
  cfg.labels.angle_text = "dynamic angle of repose 41.00";
  const io::Image labelled = render_cross_section(bed, frame, &a, cfg);
  const int w = labelled.width(), h = labelled.height(), margin = 80;
  // top margin: both have the time line; the labelled one has more text
  EXPECT_GT(dark_pixels(labelled, 0, 0, w / 2, margin), dark_pixels(bare, 0, 0, w / 2, margin));
  EXPECT_GT(dark_pixels(bare, 0, h - margin, w / 2, h), 0);  // scale bar (and the frame's own angle)
  EXPECT_GT(dark_pixels(bare, w - margin * 2, 0, w, margin), 0);  // type legend
}

TEST(Image, ScaleBarViewSideAndRotationSense) {
  EXPECT_DOUBLE_EQ(scale_bar_length(0.03), 0.005);  // a quarter of 30 mm is 7.5 mm: 5 mm
  EXPECT_DOUBLE_EQ(scale_bar_length(0.024), 0.005);
  EXPECT_DOUBLE_EQ(scale_bar_length(0.1205), 0.02);
  EXPECT_DOUBLE_EQ(scale_bar_length(0.004), 0.001);
  testing::BedSpec spec;
  const DrumFrame frame(testing::geometry_of(spec));  // axis +y
  EXPECT_EQ(view_side(frame), "seen from -y, looking along +y");
  // looking along +axis, a positive rotation about the axis is clockwise
  EXPECT_EQ(rotation_sense_in_view(1), "turning clockwise in this view");
  EXPECT_EQ(rotation_sense_in_view(-1), "turning anticlockwise in this view");
}

}  // namespace
}  // namespace grancal::analysis
