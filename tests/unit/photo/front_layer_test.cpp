// A photo of a simulated bed and the analysis of the same bed agree: the bed of
// tests/unit/analysis/synthetic_bed.hpp (spheres below a prescribed S-shaped surface, a
// ragged top layer of +-1 d, airborne particles, raised layers at the end walls) is drawn
// as the camera sees it through the front plate (the particles nearest the plate in front),
// and its front layer (the lattice layer touching the plate, the one whose end-wall rise the
// camera sees) is measured by
// analysis::measure_free_surface + measure_angle, as `grancal analyze` does. The photo's
// angle agrees with the analysis within 1 deg, and the high side is the same.
// Both fit the central part of the chord that their line cuts from the drum circle
// (analysis/angle.hpp), so the two regions coincide although the simulation's grid keeps no
// column with less than about 2 d of bed at the low wall while the photo sees the surface
// down to it; the regions are held within 0.5 mm. The upper and lower angles (fits on a
// third of the part, a few columns of a ragged surface each) are printed, not held.
#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

#include "grancal/analysis/angle.hpp"
#include "grancal/analysis/free_surface.hpp"
#include "grancal/photo/measure.hpp"
#include "rendered_photo.hpp"
#include "unit/analysis/synthetic_bed.hpp"

namespace grancal::photo {
namespace {

constexpr double px_per_m = 280 / 0.024;

struct Views {
  analysis::AngleMeasurement photo, front_layer, whole_bed;
};

Views measure_both(double slope_deg, bool high_right, std::uint64_t seed) {
  testing::BedSpec spec;  // the thesis's sugar drum
  const double R = spec.drum_radius, t = std::tan(slope_deg * pi / 180) * (high_right ? 1 : -1);
  const double c = (std::abs(t) - std::tan((slope_deg - 12) * pi / 180)) / (3 * 0.49 * R * R) * (high_right ? 1 : -1);
  spec.surface = [=](double u) { return -0.3 * R + t * u - c * u * u * u; };  // steepest in the middle
  spec.airborne = 30;
  spec.end_wall_layer_rise = 0.002;
  spec.seed = seed;
  const io::Snapshot bed = testing::make_bed(spec);

  double front_y = 1e9;
  for (const Vec3& p : bed.position) front_y = std::min(front_y, p.y);
  const double d = 2 * spec.particle_radius;
  io::Snapshot layer;
  testing::PhotoScene scene;
  scene.width = 720, scene.height = 640, scene.cx = 350, scene.cy = 330, scene.R = 280;
  for (std::size_t i = 0; i < bed.size(); ++i) {
    const Vec3& p = bed.position[i];
    if (p.y < front_y + 0.5 * d) testing::add_particle(layer, p, bed.velocity[i], bed.radius[i]);
    if (p.y < front_y + 4 * d)  // those behind are hidden
      scene.grains.push_back({p.x * px_per_m, p.z * px_per_m, bed.radius[i] * px_per_m, p.y,
                              0.75 + 0.25 * std::fmod(static_cast<double>(i) * 0.618, 1.0)});
  }
  scene.seed = seed;
  Views out;
  out.photo = measure_photo(testing::render_photo(scene), {}).angle;

  analysis::DrumGeometry g = testing::geometry_of(spec);
  g.depth = 0;  // the layer's own axial extent
  analysis::SurfaceSettings front;
  front.end_wall_exclusion_diameters = 0;
  out.front_layer = analysis::measure_angle(analysis::measure_free_surface(layer, analysis::DrumFrame(g), front), R);
  out.whole_bed = analysis::measure_angle(
      analysis::measure_free_surface(bed, analysis::DrumFrame(testing::geometry_of(spec))), R);
  return out;
}

TEST(FrontLayer, PhotoOfASimulatedBedAgreesWithItsAnalysis) {
  for (auto [slope, high_right, seed] : {std::tuple{40.0, true, 1}, std::tuple{34.0, false, 2}, std::tuple{44.0, true, 3}}) {
    const Views v = measure_both(slope, high_right, static_cast<std::uint64_t>(seed));
    std::printf("[ info ] S bed %.0f deg: photo %.3f (upper %.2f lower %.2f), front layer %.3f (upper %.2f lower %.2f), "
                "whole bed %.3f\n",
                slope, v.photo.angle_deg, v.photo.upper_deg, v.photo.lower_deg, v.front_layer.angle_deg,
                v.front_layer.upper_deg, v.front_layer.lower_deg, v.whole_bed.angle_deg);
    std::printf("[ info ]   fit region photo %.4f..%.4f m, front layer %.4f..%.4f m\n", v.photo.u_from / px_per_m,
                v.photo.u_to / px_per_m, v.front_layer.u_from, v.front_layer.u_to);
    EXPECT_NEAR(v.photo.angle_deg, v.front_layer.angle_deg, 1.0) << slope;
    EXPECT_NEAR(v.photo.u_from / px_per_m, v.front_layer.u_from, 0.0005) << slope;
    EXPECT_NEAR(v.photo.u_to / px_per_m, v.front_layer.u_to, 0.0005) << slope;
    EXPECT_EQ(v.photo.high_side, v.front_layer.high_side);
  }
}

}  // namespace
}  // namespace grancal::photo
