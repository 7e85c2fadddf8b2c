// A spinning cylinder wall drags a resting particle: the wall's surface velocity
// Omega x (p - axis point) enters the tangential relative velocity v_i - v_j (PHYSICS.md
// "Tangential force"). At the bottom of a drum spinning at omega about +y the wall moves at
// -omega R_drum along x; while the contact slides, Coulomb friction accelerates the sphere at
//   a = mu g   (along the wall's motion)
// and brakes the drum with the axial torque -mu m g R_drum (the drive supplies the opposite).
#include <gtest/gtest.h>

#include <cmath>

#include "grancal/sim/step.hpp"
#include "scenes.hpp"

using namespace grancal;
using namespace grancal::verification;

namespace {

constexpr double radius = 5e-3, drum_radius = 0.02, mu = 0.3;

struct DrumRun {
  double vx = 0.0, wy = 0.0, time = 0.0, axial_torque = 0.0, mass = 0.0;
};

DrumRun drag(double omega, double duration) {
  SceneSpec spec = one_type_scene(soft(), soft_wall(), {0.5, mu, 0.0}, RollingModel::none,
                                  {0.0, 0.0, -standard_gravity}, 0.2 * radius);
  CylinderWall drum;
  drum.axis = {0.0, 1.0, 0.0};
  drum.radius = drum_radius;
  drum.half_length = 0.05;
  drum.type = 1;
  drum.spin.omega = omega;
  spec.cylinders.push_back(drum);
  const Model model = compile_with_recommended_dt(spec, radius, 0.1);
  State s;
  const double m = sphere_mass(soft().density, radius);
  const double delta = hertz_resting_overlap(m, radius, y_star_of(soft(), soft_wall()), standard_gravity);
  s.particles.add(0, radius, soft().density, {0.0, 0.0, -drum_radius + radius - delta});
  run_steps(model, s, static_cast<std::int64_t>(duration / model.dt));
  return {s.particles.v[0].x, s.particles.w[0].y, s.time, s.wall_loads.at(0).axial_torque, m};
}

}  // namespace

TEST(SpinningDrum, WallVelocityDragsRestingParticle) {
  const ScopedThreads one_thread(1);
  const double omega = 5.0;  // wall speed 0.1 m/s: slides until t = 2 V / (7 mu g) = 9.7 ms
  const DrumRun r = drag(omega, 0.004);
  const double expected = -mu * standard_gravity * r.time;
  EXPECT_NEAR(r.vx, expected, 0.02 * std::abs(expected));
  // the friction force -mu m g x at the contact (0, 0, -R) spins it up: I dw_y/dt = R mu m g
  //   =>  w_y = (5/2) mu g t / R  (the bottom of the sphere follows the wall)
  const double w_expected = 2.5 * mu * standard_gravity * r.time / radius;
  EXPECT_NEAR(r.wy, w_expected, 0.02 * w_expected);
  const double torque = -mu * r.mass * standard_gravity * drum_radius;
  EXPECT_NEAR(r.axial_torque, torque, 0.02 * std::abs(torque));
}

TEST(SpinningDrum, StaysAtRestWithoutSpin) {
  const ScopedThreads one_thread(1);
  const DrumRun r = drag(0.0, 0.004);
  EXPECT_LT(std::abs(r.vx), 1e-6);
  EXPECT_LT(std::abs(r.axial_torque), 1e-9);
}
