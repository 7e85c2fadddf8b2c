#include "grancal/analysis/velocity_profile.hpp"

#include <gtest/gtest.h>

#include "synthetic_bed.hpp"

namespace grancal::analysis {
namespace {

using testing::BedSpec;

// Bed at 35 deg: particles within delta of the surface flow downhill with speed
// U (1 - 2 depth / delta) ... linear from +U at the surface to -U at depth delta, i.e.
// zero at delta / 2; deeper particles turn with the wall. The active layer ends where the
// downhill velocity changes sign: at delta / 2 below the line (to within a bin).
TEST(VelocityProfile, ActiveLayerEndsWhereTheVelocityChangesSign) {
  const double theta = 35 * pi / 180, delta = 0.008, U = 0.1;
  BedSpec spec;
  spec.ragged = 0;
  spec.surface = testing::inclined_surface(35, spec.drum_radius);
  io::Snapshot bed = testing::make_bed(spec);
  const DrumFrame frame(testing::geometry_of(spec));
  const AngleMeasurement a = measure_angle(measure_free_surface(bed, frame), frame.radius());
  const Vec3 downhill{-std::cos(theta), 0, -std::sin(theta)};  // high side at +x
  const Vec3 n{-std::sin(theta), 0, std::cos(theta)};
  const double offset = a.fit.intercept / std::sqrt(1 + a.fit.slope * a.fit.slope);
  for (std::size_t i = 0; i < bed.size(); ++i) {
    const double depth = offset - dot(n, bed.position[i]);
    bed.velocity[i] = downhill * (depth < delta ? U * (1 - 2 * depth / delta) : -U);
  }
  const VelocityProfile p = measure_velocity_profile(bed, frame, a);
  const double d = 2 * spec.particle_radius;
  EXPECT_NEAR(p.active_layer_thickness, delta / 2, d);
  EXPECT_GT(p.surface_speed, 0.5 * U);
  // deep bed: -U projected on the fitted downhill direction, -U cos(angle error); an
  // error below 0.3 deg leaves |1 - cos| < 1.4e-5
  EXPECT_NEAR(p.velocity.back(), -U, 1.4e-5 * U);
  ASSERT_GT(p.depth.size(), 10u);
}

}  // namespace
}  // namespace grancal::analysis
