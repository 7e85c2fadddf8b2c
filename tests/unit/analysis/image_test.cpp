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
  io::Image by_type = render_cross_section(bed, frame, nullptr, {200, ColourBy::type, 0});
  EXPECT_EQ(by_type.width(), 240);  // no colour bar
}

}  // namespace
}  // namespace grancal::analysis
