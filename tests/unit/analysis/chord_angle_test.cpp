#include "grancal/analysis/chord_angle.hpp"

#include <cmath>
#include <gtest/gtest.h>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::analysis {
namespace {

SurfaceProfile profile_of(double (*f)(double), double from, double to, int n) {
  SurfaceProfile p;
  for (int k = 0; k < n; ++k) {
    const double u = from + (to - from) * k / (n - 1);
    p.u.push_back(u);
    p.v.push_back(f(u));
  }
  return p;
}

// A plane surface: the chord angle is the plane's inclination, either way up.
TEST(ChordAngle, PlaneSurface) {
  const SurfaceProfile up = profile_of([](double u) { return std::tan(35 * pi / 180) * u - 0.3; }, -0.8, 0.8, 50);
  EXPECT_NEAR(chord_angle_deg(up, 1.0), 35.0, 1e-9);
  const SurfaceProfile down = profile_of([](double u) { return -std::tan(20 * pi / 180) * u; }, -0.9, 0.7, 33);
  EXPECT_NEAR(chord_angle_deg(down, 1.0), 20.0, 1e-9);
}

// A cubic S-shape v = a u^3 + b u, R = 2, h = R/5 = 0.4. Without an end window the chord
// rises by 2 (a h^3 + b h): angle atan(a h^2 + b). With a window +-w about each end, the
// least-squares line's value at the end is the window's mean of v (points symmetric about
// it) plus the slope times their mean offset (0): a (h^3 + h w^2) + b h, so the angle is
// atan(a (h^2 + w^2) + b).
TEST(ChordAngle, CubicSurfaceUsesTheChordEnds) {
  const SurfaceProfile p = profile_of([](double u) { return 0.5 * u * u * u + 0.6 * u; }, -1.5, 1.5, 3001);
  const double h = 0.4, w = 0.2;  // window 0.1 R
  EXPECT_NEAR(chord_angle_deg(p, 2.0, 0.2, 0.0), std::atan(0.5 * h * h + 0.6) * 180 / pi, 1e-4);
  EXPECT_NEAR(chord_angle_deg(p, 2.0), std::atan(0.5 * (h * h + w * w) + 0.6) * 180 / pi, 2e-3);
}

// A ragged plane (+-0.01 R alternating about a 30 deg plane, the grain scale of a photo,
// in the phase that puts +0.01 at the right chord end and -0.01 at the left): the bare
// interpolation tilts the chord by atan(tan 30 + 0.02 / 0.4) - 30 = 2.1 deg; the windowed
// ends (61 points each, mean offset +-0.01/61) keep it within 0.1 deg.
TEST(ChordAngle, RaggedPlaneAveragedOverTheEndWindows) {
  SurfaceProfile p;
  for (int k = -300; k <= 300; ++k) {
    const double u = k / 300.0;
    p.u.push_back(u);
    p.v.push_back(std::tan(30 * pi / 180) * u + 0.01 * (k > 0 ? 1 : -1) * (k % 2 ? -1 : 1));
  }
  EXPECT_NEAR(chord_angle_deg(p, 1.0), 30.0, 0.1);
  EXPECT_GT(std::abs(chord_angle_deg(p, 1.0, 0.2, 0.0) - 30.0), 1.0);
}

TEST(ChordAngle, SurfaceShortOfAChordEndIsAnError) {
  const SurfaceProfile p = profile_of([](double u) { return u; }, -0.1, 0.8, 10);
  EXPECT_THROW(chord_angle_deg(p, 1.0), Error);
}

}  // namespace
}  // namespace grancal::analysis
