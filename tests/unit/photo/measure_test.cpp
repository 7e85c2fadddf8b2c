#include "grancal/photo/measure.hpp"

#include <cstdio>
#include <fmt/format.h>
#include <gtest/gtest.h>

#include "grancal/core/error.hpp"
#include "rendered_photo.hpp"

namespace grancal::photo {
namespace {

using testing::Lighting;
using testing::PhotoScene;

struct Case {
  double angle_deg;
  Lighting lighting;
  double cx, cy, R;  // drum in a 800 x 600 frame
  bool high_right;
};

std::string name(const Case& c) {
  return fmt::format("{:.0f} deg {} at ({:.0f}, {:.0f}) R {:.0f} high {}", c.angle_deg,
                     c.lighting == Lighting::front ? "front-lit" : "backlit", c.cx, c.cy, c.R, c.high_right ? "right" : "left");
}

// Surface 0.32 R below the centre (30 % fill) up to 40 deg; steeper beds at 0.1 R (44 %)
// so that the surface reaches both chord ends at +-D/10.
std::function<double(double)> surface_of(const Case& c) {
  return testing::plane_surface(c.angle_deg, c.R, c.angle_deg > 40 ? 0.1 : 0.32, c.high_right);
}

PhotoScene scene_of(const Case& c, std::uint64_t seed, double grains_per_radius = 150) {
  PhotoScene s;
  s.lighting = c.lighting;
  s.cx = c.cx, s.cy = c.cy, s.R = c.R;
  s.grain_radius = c.R / grains_per_radius;
  s.surface = surface_of(c);
  s.seed = seed;
  return s;
}

class RenderedPlane : public ::testing::TestWithParam<Case> {};

// A plane bed surface at a known angle, photographed with glare, uneven exposure,
// vignetting, blur and noise, grains of R/150 (a powder, the scale the chord angle's
// instruments are for): the drum circle is found within 1.5 px, the line-fit angle and the
// chord angle are within 0.5 deg of the plane's angle, the fill fraction within 0.02 of the
// exact one (the grain tops and the rim margin), the lighting and the high side right.
TEST_P(RenderedPlane, AngleAndChordWithinHalfADegree) {
  const Case c = GetParam();
  const PhotoMeasurement m = measure_photo(testing::render_photo(scene_of(c, 7)), {});
  std::printf("[ info ] %s: angle %.3f, chord %.3f, fill %.3f (exact %.3f), circle (%.2f, %.2f) r %.2f\n", name(c).c_str(),
              m.angle.angle_deg, m.chord_angle_deg, m.fill_fraction,
              testing::fill_fraction_below(surface_of(c), c.R), m.drum.x,
              m.drum.y, m.drum.r);
  EXPECT_NEAR(m.angle.angle_deg, c.angle_deg, 0.5) << name(c);
  EXPECT_NEAR(m.chord_angle_deg, c.angle_deg, 0.5) << name(c);
  EXPECT_NEAR(m.drum.x, c.cx, 1.5);
  EXPECT_NEAR(m.drum.y, c.cy, 1.5);
  EXPECT_NEAR(m.drum.r, c.R, 1.5);
  EXPECT_NEAR(m.fill_fraction, testing::fill_fraction_below(surface_of(c), c.R), 0.02);
  EXPECT_EQ(m.lighting, c.lighting == Lighting::front ? BedLighting::bright : BedLighting::dark);
  if (c.angle_deg > 0) {
    EXPECT_EQ(m.high_side, c.high_right ? "right" : "left");
  }
}

std::vector<Case> cases() {
  std::vector<Case> out;
  for (Lighting l : {Lighting::front, Lighting::back})
    for (double a : {0.0, 10.0, 20.0, 30.0, 40.0, 50.0, 60.0}) out.push_back({a, l, 400, 300, 230, true});
  for (Lighting l : {Lighting::front, Lighting::back}) {
    out.push_back({35, l, 300, 260, 150, false});  // small drum, off centre, high on the left
    out.push_back({45, l, 420, 310, 285, true});   // drum nearly filling the frame
    out.push_back({25, l, 520, 330, 190, false});
  }
  return out;
}

INSTANTIATE_TEST_SUITE_P(Spread, RenderedPlane, ::testing::ValuesIn(cases()));

// Coarse grains (R/50; sugar in the thesis's drum is R/45) make the surface ragged by about
// a grain radius, 0.02 R: the line fit is held to 1 deg here (as analysis' coarse glass-bead
// bed is held to 1.5 deg); the chord, from two windows of 0.2 R, is noisier still and only
// printed (docs/PHOTOS.md gives the figures).
TEST(RenderedCoarse, LineFitAngleWithinOneDegree) {
  for (Lighting l : {Lighting::front, Lighting::back})
    for (double a : {15.0, 35.0, 55.0}) {
      const Case c{a, l, 400, 300, 230, true};
      for (std::uint64_t seed : {1, 2}) {
        const PhotoMeasurement m = measure_photo(testing::render_photo(scene_of(c, seed, 50)), {});
        std::printf("[ info ] coarse %s seed %d: angle %.3f, chord %.3f\n", name(c).c_str(), static_cast<int>(seed),
                    m.angle.angle_deg, m.chord_angle_deg);
        EXPECT_NEAR(m.angle.angle_deg, a, 1.0) << name(c) << " seed " << seed;
      }
    }
}

}  // namespace
}  // namespace grancal::photo
