#include "grancal/analysis/angle.hpp"

#include <cmath>
#include <cstdio>
#include <gtest/gtest.h>

#include "grancal/core/error.hpp"
#include "synthetic_bed.hpp"

namespace grancal::analysis {
namespace {

using testing::BedSpec;

double measured_angle(const BedSpec& spec, int* high_side = nullptr, AngleMeasurement* out = nullptr) {
  const io::Snapshot bed = testing::make_bed(spec);
  const DrumFrame frame(testing::geometry_of(spec));
  const SurfaceProfile surface = measure_free_surface(bed, frame);
  const AngleMeasurement m = measure_angle(surface, frame.radius());
  if (high_side) *high_side = m.high_side;
  if (out) *out = m;
  return m.angle_deg;
}

class InclinedBed : public ::testing::TestWithParam<double> {};

// A plane chord inclined at theta, ragged top layer (+-1 d), 40 airborne particles and
// end-wall layers raised by 3 mm: the fitted angle atan|b| is within 0.3 deg of theta.
TEST_P(InclinedBed, SugarDrumAngleWithinThreeTenthsOfADegree) {
  const double theta = GetParam();
  BedSpec spec;
  spec.surface = testing::inclined_surface(theta, spec.drum_radius);
  spec.airborne = 40;
  spec.end_wall_layer_rise = 0.003;
  for (std::uint64_t seed : {1, 2, 3}) {
    spec.seed = seed;
    int high = 0;
    const double measured = measured_angle(spec, &high);
    EXPECT_NEAR(measured, theta, 0.3) << "seed " << seed;
    std::printf("[ info ] inclined %.0f deg, seed %d: measured %.3f deg\n", theta, static_cast<int>(seed), measured);
    if (theta > 0) {
      EXPECT_EQ(high, 1);
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Angles, InclinedBed, ::testing::Values(0.0, 30.0, 45.0));

TEST(Angle, HighSideFollowsTheSurface) {
  BedSpec spec;
  spec.surface = testing::inclined_surface(40, spec.drum_radius, false);
  int high = 0;
  EXPECT_NEAR(measured_angle(spec, &high), 40.0, 0.3);
  EXPECT_EQ(high, -1);
}

// Glass-bead drum of Xu et al. (2010): D 0.241 m, L 0.064 m, d 10.14 mm, about 1,200 beads
// (6 axial layers): a coarse bed with ~15 grid columns; we hold it to 1.5 deg.
TEST(Angle, CoarseGlassBeadBed) {
  for (double theta : {35.0, 42.0}) {
    BedSpec spec;
    spec.drum_radius = 0.1205;
    spec.depth = 0.064;
    spec.particle_radius = 0.00507;
    spec.surface = testing::inclined_surface(theta, spec.drum_radius);
    spec.airborne = 5;
    const io::Snapshot bed = testing::make_bed(spec);
    EXPECT_GT(bed.size(), 500u);  // simple-cubic lattice, 6 axial layers: ~600 beads
    EXPECT_LT(bed.size(), 1500u);
    const double measured = measured_angle(spec);
    EXPECT_NEAR(measured, theta, 1.5) << "theta " << theta;
    std::printf("[ info ] glass bed %.0f deg: measured %.3f deg\n", theta, measured);
  }
}

// S-shaped surface, piecewise linear: lower part 32 deg, middle 50 deg, upper part 38 deg,
// the steep middle spanning +-0.06 R about the chord centre, inside the central part's
// middle third. Upper and lower angles within 1 deg; s_shape > 0.
TEST(Angle, SShapedSurfaceUpperAndLowerAngles) {
  BedSpec spec;
  const double R = spec.drum_radius, w = 0.06 * R, uc = 0.32 * R * std::sin(40 * pi / 180);
  const double tl = std::tan(32 * pi / 180), tm = std::tan(50 * pi / 180), tu = std::tan(38 * pi / 180);
  const double v0 = -0.32 * R / std::cos(40 * pi / 180) + std::tan(40 * pi / 180) * uc;
  spec.surface = [=](double u) {
    if (u < uc - w) return v0 - tm * w + tl * (u - (uc - w));
    if (u > uc + w) return v0 + tm * w + tu * (u - (uc + w));
    return v0 + tm * (u - uc);
  };
  AngleMeasurement m;
  measured_angle(spec, nullptr, &m);
  EXPECT_NEAR(m.lower_deg, 32.0, 1.0);
  EXPECT_NEAR(m.upper_deg, 38.0, 1.0);
  EXPECT_NEAR(m.upper_lower_mean_deg, 35.0, 1.0);
  EXPECT_GT(m.s_shape_deg, 3.0);
  std::printf("[ info ] S surface: lower %.3f upper %.3f middle %.3f\n", m.lower_deg, m.upper_deg, m.middle_deg);
}

// A parabolic surface v = a + b u + c u^2 (midpoint u = 0) has curvature
// kappa = 2c / (1 + b^2)^(3/2) there; the least-squares parabola reproduces it exactly.
TEST(Angle, CurvatureOfAParabolicSurface) {
  SurfaceProfile p;
  const double b = 0.5, c = 10.0;
  for (int k = -20; k <= 20; ++k) {
    const double u = 0.001 * k;
    p.u.push_back(u);
    p.v.push_back(-0.01 + b * u + c * u * u);
  }
  const AngleMeasurement m = measure_angle(p, 0.05, {0.0});  // a drum whose chord holds the whole profile
  EXPECT_NEAR(m.curvature, 2 * c / std::pow(1 + b * b, 1.5), 1e-9 * c);
  EXPECT_NEAR(m.curvature_normalized, m.curvature * 0.05, 1e-12);
  // a symmetric parabola leaves the mean slope b: atan(0.5) = 26.565 deg
  EXPECT_NEAR(m.angle_deg, 26.5651, 1e-3);
}

// The central part belongs to the drum, not to the detector: an S-shaped surface seen down to
// the wall (a photo) and the same surface whose low end stops 2 mm short of the wall and whose
// high end runs up the wall (a simulation's grid) give one fit region and one angle. The
// region is the chord that the fitted line cuts from the circle, less 15 % at each end.
TEST(Angle, TheCentralPartIsThatOfTheDrumsChord) {
  const double R = 0.024, f = 0.15;
  auto surface = [](double u) { return -0.006 + 0.75 * u - 600 * u * u * u; };  // steepest in the middle
  SurfaceProfile seen_to_the_wall, stops_short;
  for (double u = -R; u <= R; u += 0.00025) {
    const double v = surface(u);
    if (u * u + v * v >= R * R) continue;
    seen_to_the_wall.u.push_back(u), seen_to_the_wall.v.push_back(v);
    stops_short.u.push_back(u), stops_short.v.push_back(u < 0 && u * u + v * v > (R - 0.002) * (R - 0.002) ? NAN : v);
  }
  SurfaceProfile grid;  // drop the short end, add columns bounded by the wall beyond the high end
  for (std::size_t k = 0; k < stops_short.u.size(); ++k) {
    if (std::isfinite(stops_short.v[k])) grid.u.push_back(stops_short.u[k]), grid.v.push_back(stops_short.v[k]);
  }
  for (double u = grid.u.back() + 0.00025; u < R; u += 0.00025) grid.u.push_back(u), grid.v.push_back(std::sqrt(R * R - u * u));
  const AngleMeasurement a = measure_angle(seen_to_the_wall, R), b = measure_angle(grid, R);
  // the region is the line's chord less f at each end
  const double qa = 1 + a.fit.slope * a.fit.slope, qb = 2 * a.fit.intercept * a.fit.slope,
               qc = a.fit.intercept * a.fit.intercept - R * R, root = std::sqrt(qb * qb - 4 * qa * qc);
  const double u1 = (-qb - root) / (2 * qa), u2 = (-qb + root) / (2 * qa);
  EXPECT_NEAR(a.u_from, u1 + f * (u2 - u1), 1e-12);
  EXPECT_NEAR(a.u_to, u2 - f * (u2 - u1), 1e-12);
  EXPECT_NEAR(b.angle_deg, a.angle_deg, 0.02);
  EXPECT_NEAR(b.u_from, a.u_from, 0.0001);
  EXPECT_NEAR(b.u_to, a.u_to, 0.0001);
  // the power of the test: the measured extents less 15 % would have fitted different parts
  const double ext_from = grid.u.front() + f * (grid.u.back() - grid.u.front()),
               ext_to = grid.u.back() - f * (grid.u.back() - grid.u.front());
  const double by_extent = std::atan(fit_line(grid, ext_from, ext_to).slope) * 180 / pi;
  std::printf("[ info ] chord region %.5f..%.5f m: %.3f deg seen to the wall, %.3f deg on the grid; by the grid's "
              "extent %.5f..%.5f m: %.3f deg\n",
              a.u_from, a.u_to, a.angle_deg, b.angle_deg, ext_from, ext_to, by_extent);
  EXPECT_GT(std::abs(by_extent - a.angle_deg), 0.5);
}

// front_layer_of keeps the particles within the layer's thickness of the front end wall
// (-axis, at -depth/2), which measure_free_surface measures with front_layer_diameters.
TEST(FrontLayerOf, KeepsTheLayerAtTheFrontWall) {
  BedSpec spec;
  spec.surface = testing::inclined_surface(30, spec.drum_radius);
  const io::Snapshot bed = testing::make_bed(spec);
  const DrumFrame frame(testing::geometry_of(spec));
  const double d = 2 * io::mean_radius(bed), front = -spec.depth / 2;
  const io::Snapshot layer = front_layer_of(bed, frame, 2.0);
  std::size_t expected = 0;
  for (const Vec3& p : bed.position) expected += frame.project(p).s <= front + 2 * d ? 1 : 0;
  EXPECT_EQ(layer.size(), expected);
  EXPECT_GT(layer.size(), 0u);
  EXPECT_LT(layer.size(), bed.size() / 4);
  for (const Vec3& p : layer.position) EXPECT_LE(frame.project(p).s, front + 2 * d);
  EXPECT_THROW(front_layer_of(bed, frame, 0.0), ParameterError);
  SurfaceSettings only_layer;
  only_layer.front_layer_diameters = 2.0;
  EXPECT_EQ(measure_free_surface(bed, frame, only_layer).particles_used, expected);
}

TEST(Angle, BadInputs) {
  const DrumFrame frame(testing::geometry_of(BedSpec{}));
  EXPECT_THROW(measure_free_surface(io::Snapshot{}, frame), Error);
  io::Snapshot far;
  testing::add_particle(far, {1.0, 0, 0}, {}, 0.0005);  // outside the drum
  EXPECT_THROW(measure_free_surface(far, frame), Error);
  io::Snapshot cloud;  // a dilute cloud: no dense bed anywhere
  Random rng(3);
  for (int i = 0; i < 50; ++i) testing::add_particle(cloud, {rng.uniform(-0.015, 0.015), rng.uniform(-0.01, 0.01), rng.uniform(-0.015, 0.015)}, {}, 0.00053);
  EXPECT_THROW(measure_free_surface(cloud, frame), Error);
  SurfaceProfile p{{0, 1, 2}, {0, 1, 2}};
  EXPECT_THROW(measure_angle(p, 1.0, {0.6}), ParameterError);
  EXPECT_THROW(measure_angle(p, 0.0), ParameterError);  // no drum, no chord
}

}  // namespace
}  // namespace grancal::analysis
