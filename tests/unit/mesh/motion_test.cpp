#include "grancal/mesh/motion.hpp"

#include <gtest/gtest.h>

#include <vector>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "unit/mesh/mesh_test_util.hpp"

namespace grancal::mesh {
namespace {

using testing::expect_near;

TEST(Motion, RpmAndPeriodGiveOmega) {
  // omega = 2 pi n / 60
  EXPECT_NEAR(rotation_rpm({}, {0, 1, 0}, 30.0).omega, pi, 1e-15);
  EXPECT_NEAR(rotation_period({}, {0, 1, 0}, 2.0).omega, pi, 1e-15);
  EXPECT_NEAR(rotation_rpm({}, {0, 1, 0}, -60.0).omega, -2.0 * pi, 1e-15);
  EXPECT_NEAR(norm(rotation_rpm({}, {0, 3, 4}, 1.0).axis), 1.0, 1e-15);
}

TEST(Motion, AngleWithRampEqualsClosedForm) {
  const double T = 0.4;
  const MeshMotion m = rotation_rpm({}, {0, 0, 1}, 12.0, T);
  const double w = m.omega;
  for (double t : {0.0, 0.05, 0.2, 0.39, 0.4, 0.41, 1.0, 7.5}) {
    // angle = 0.5 omega t^2 / T for t < T, omega (t - T/2) after
    const double expected = t < T ? 0.5 * w * t * t / T : w * (t - 0.5 * T);
    EXPECT_NEAR(rotation_angle(m, t), expected, 1e-14 * (1.0 + std::abs(expected))) << "t = " << t;
    EXPECT_NEAR(angular_speed(m, t), w * std::min(t / T, 1.0), 1e-14) << "t = " << t;
  }
  EXPECT_EQ(rotation_angle(m, -1.0), 0.0);
  // Without a ramp: angle = omega t.
  const MeshMotion steady = rotation_rpm({}, {0, 0, 1}, 12.0);
  EXPECT_NEAR(rotation_angle(steady, 2.5), steady.omega * 2.5, 1e-14);
}

TEST(Motion, AngleIsTheIntegralOfAngularSpeed) {
  const MeshMotion m = rotation_rpm({}, {1, 0, 0}, 20.0, 0.3);
  // Trapezoid rule on a piecewise-linear speed with a node at T (i = 300) is exact.
  double integral = 0.0;
  const int n = 900;
  const double t_end = 0.9, dt = t_end / n;
  for (int i = 0; i < n; ++i) integral += 0.5 * dt * (angular_speed(m, i * dt) + angular_speed(m, (i + 1) * dt));
  EXPECT_NEAR(rotation_angle(m, t_end), integral, 1e-12);
}

TEST(Motion, ContinuedRotationPicksUpAngleAndSpeedAndRampsToTheNewSpeed) {
  // a speed ladder's step: 10 rpm from rest over 0.2 s, then at t0 = 1.3 s on to 50 rpm over 0.2 s
  const MeshMotion first = rotation_rpm({0.0, 0.1, 0.0}, {0, 1, 0}, 10.0, 0.2);
  const double t0 = 1.3, T = 0.2;
  const MeshMotion next = continued(first, t0, 2.0 * pi * 50.0 / 60.0, T);
  EXPECT_EQ(rotation_angle(next, t0), rotation_angle(first, t0));  // no jump of the walls
  EXPECT_EQ(angular_speed(next, t0), angular_speed(first, t0));
  for (double t : {0.0, 0.7, t0 - 1e-9}) EXPECT_EQ(angular_speed(next, t), first.omega) << "before the step: the old speed";
  const double w0 = first.omega, w = next.omega;
  for (double s : {0.05, 0.1, 0.199, 0.2, 0.5, 3.0}) {
    // closed form: w0 + (w - w0) min(s / T, 1); angle a0 + w0 s + (w - w0) s^2 / (2T), then a0 + (w0 + w) T / 2 + w (s - T)
    const double a0 = rotation_angle(first, t0);
    const double speed = w0 + (w - w0) * std::min(s / T, 1.0);
    const double angle = s < T ? a0 + w0 * s + 0.5 * (w - w0) * s * s / T : a0 + 0.5 * (w0 + w) * T + w * (s - T);
    EXPECT_NEAR(angular_speed(next, t0 + s), speed, 1e-13) << "s = " << s;
    EXPECT_NEAR(rotation_angle(next, t0 + s), angle, 1e-13 * (1.0 + angle)) << "s = " << s;
  }
  // and from t0 on the angle is the speed's integral (trapezoid: exact on the linear pieces)
  double integral = 0.0;
  const int n = 2500;
  const double t_end = 1.8, dt = (t_end - t0) / n;  // a node at t0 + T
  for (int i = 0; i < n; ++i)
    integral += 0.5 * dt * (angular_speed(next, t0 + i * dt) + angular_speed(next, t0 + (i + 1) * dt));
  EXPECT_NEAR(rotation_angle(next, t_end) - rotation_angle(next, t0), integral, 1e-11);
}

TEST(Motion, FromRestTheRampIsTheSameBitsAsBeforeTheLadder) {
  // omega_from = start_time = start_angle = 0 must leave the plain ramp's arithmetic unchanged
  // (a single-speed run is bitwise what it was)
  const MeshMotion m = rotation_rpm({}, {0, 0, 1}, 37.0, 0.3);
  for (double t : {0.0, 0.013, 0.29, 0.3, 0.31, 2.7}) {
    const double old_angle = t < 0.3 ? 0.5 * m.omega * t * t / 0.3 : m.omega * (t - 0.5 * 0.3);
    const double old_speed = t < 0.3 ? m.omega * t / 0.3 : m.omega;
    EXPECT_EQ(rotation_angle(m, t), old_angle) << t;
    EXPECT_EQ(angular_speed(m, t), old_speed) << t;
  }
}

TEST(Motion, WallVelocityIsOmegaCrossLeverPlusTranslation) {
  MeshMotion m = rotation_rpm({1.0, 2.0, 0.0}, {0, 0, 1}, 60.0);  // omega = 2 pi
  m.velocity = {0.0, 0.0, 0.5};
  // p - c(t) at t = 1: p = (2, 2, 0.5 + 3), c(1) = (1, 2, 0.5); lever (1, 0, 3)
  // Omega x lever = (0,0,2pi) x (1,0,3) = (0, 2pi, 0); plus v.
  expect_near(wall_velocity(m, 1.0, {2.0, 2.0, 3.5}), Vec3{0.0, 2.0 * pi, 0.5}, 1e-14);
}

TEST(Motion, WallVelocityMatchesTimeDerivativeOfBodyToWorld) {
  MeshMotion m = rotation_rpm({0.1, -0.2, 0.3}, {1, 2, 2}, 25.0, 0.2);
  m.velocity = {0.3, -0.1, 0.2};
  const Vec3 body{0.5, 0.4, -0.3};
  for (double t : {0.1, 0.35, 0.7}) {  // away from the ramp's end, where the acceleration jumps
    const double h = 1e-6;
    const Vec3 fd = (body_to_world(m, t + h).apply(body) - body_to_world(m, t - h).apply(body)) / (2.0 * h);
    const Vec3 p = body_to_world(m, t).apply(body);
    expect_near(wall_velocity(m, t, p), fd, 1e-7);  // central difference, O(h^2) error
  }
}

TEST(Motion, BodyFrameMappingInvertsTheMotion) {
  MeshMotion m = rotation_period({0.0, 0.0, 1.0}, {0, 1, 0}, 3.0, 0.5);
  m.velocity = {1.0, 0.0, 0.0};
  const RigidTransform T = body_to_world(m, 1.7);
  const Vec3 p{0.2, 0.3, -0.4};
  expect_near(T.apply_inverse(T.apply(p)), p, 1e-14);
  // Points on the axis stay on the (moving) axis.
  expect_near(T.apply(m.axis_point + m.axis * 0.7), axis_point_at(m, 1.7) + m.axis * 0.7, 1e-14);
  // Distance to the axis is preserved by the rotation.
  const Vec3 q = T.apply(p) - axis_point_at(m, 1.7);
  const Vec3 q0 = p - m.axis_point;
  EXPECT_NEAR(norm(q - m.axis * dot(q, m.axis)), norm(q0 - m.axis * dot(q0, m.axis)), 1e-14);
  // After a quarter turn at full speed (t = T/2 + P/4) about +y: R(90 deg) (x, y, z) = (z, y, -x).
  const MeshMotion r = rotation_period({}, {0, 1, 0}, 3.0, 0.5);
  expect_near(body_to_world(r, 0.25 + 0.75).apply({1.0, 0.0, 0.0}), Vec3{0.0, 0.0, -1.0}, 1e-14);
}

TEST(Motion, MoveVerticesAppliesTheTransform) {
  const MeshMotion m = translation({1.0, 2.0, 3.0});
  const std::vector<Vec3> body{{0, 0, 0}, {1, 1, 1}};
  std::vector<Vec3> world(2);
  move_vertices(body, body_to_world(m, 2.0), world);
  expect_near(world[1], Vec3{3.0, 5.0, 7.0}, 1e-15);
  expect_near(wall_velocity(m, 2.0, world[1]), Vec3{1.0, 2.0, 3.0}, 1e-15);
  EXPECT_EQ(norm(angular_velocity(static_motion(), 1.0)), 0.0);
}

TEST(Motion, InvalidMotionIsAnError) {
  EXPECT_THROW(rotation_rpm({}, {0, 0, 0}, 10.0), ParameterError);
  EXPECT_THROW(rotation_rpm({}, {0, 0, 1}, 10.0, -1.0), ParameterError);
  EXPECT_THROW(rotation_period({}, {0, 0, 1}, 0.0), ParameterError);
  EXPECT_THROW(translation({std::numeric_limits<double>::quiet_NaN(), 0, 0}), ParameterError);
}

}  // namespace
}  // namespace grancal::mesh
