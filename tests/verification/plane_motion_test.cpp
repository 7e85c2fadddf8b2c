// One sphere on a plane under gravity against closed forms: the Hertz resting overlap,
// slip-to-roll transition (Coulomb friction) and rolling resistance (CDT deceleration).
#include <gtest/gtest.h>

#include <cmath>

#include "grancal/sim/step.hpp"
#include "scenes.hpp"

using namespace grancal;
using namespace grancal::verification;

namespace {

constexpr double radius = 5e-3;

// Hertz resting overlap (3 m g / (4 Y* sqrt(R)))^(2/3), wall of the same material.
double resting_overlap(double m) {
  return hertz_resting_overlap(m, radius, y_star_of(soft(), soft_wall()), standard_gravity);
}

struct PlaneScene {
  Model model;
  State state;
  ParticleId pid = 0;
  double mass = 0.0;
};

// A sphere on the plane z = 0 with gravity -g z, placed at its Hertz resting overlap.
PlaneScene sphere_on_plane(const PairCoefficients& pair, RollingModel rolling, const Vec3& v, const Vec3& w,
                           double speed_scale) {
  SceneSpec spec = one_type_scene(soft(), soft_wall(), pair, rolling, {0.0, 0.0, -standard_gravity}, 0.2 * radius);
  spec.planes.push_back(PlaneWall{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 1, {}});
  PlaneScene sc{compile_with_recommended_dt(spec, radius, speed_scale), State{}, 0, sphere_mass(soft().density, radius)};
  const double delta = resting_overlap(sc.mass);
  sc.pid = sc.state.particles.add(0, radius, soft().density, {0.0, 0.0, radius - delta}, v, w);
  return sc;
}

}  // namespace

// Resting sphere: after the damped normal oscillation dies out the overlap is
// (3 m g / (4 Y* sqrt(R)))^(2/3) within 1%. Starts just touching (delta = 0) at rest.
TEST(RestingSphere, HertzOverlapUnderGravity) {
  const ScopedThreads one_thread(1);
  SceneSpec spec = one_type_scene(soft(), soft_wall(), {0.3, 0.5, 0.0}, RollingModel::epsd2,
                                  {0.0, 0.0, -standard_gravity}, 0.2 * radius);
  spec.planes.push_back(PlaneWall{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 1, {}});
  const Model model = compile_with_recommended_dt(spec, radius, 0.1);
  State s;
  s.particles.add(0, radius, soft().density, {0.0, 0.0, radius});
  run_steps(model, s, 4000);
  const double expected = resting_overlap(sphere_mass(soft().density, radius));
  const double delta = radius - s.particles.x[0].z;
  EXPECT_NEAR(delta, expected, 0.01 * expected);
  EXPECT_LT(std::abs(s.particles.v[0].z), 1e-4 * std::sqrt(standard_gravity * expected)) << "not settled";
  // the plane carries the weight: F_wall = m g (to the 1% of the settled state)
  ASSERT_EQ(s.wall_loads.size(), 1u);
  const double weight = s.particles.mass[0] * standard_gravity;
  EXPECT_NEAR(-s.wall_loads[0].force.z, weight, 0.01 * weight);
}

// Slip to roll (Coulomb sliding, then no-slip): launched at v0 without spin, friction
// decelerates it at mu g and spins it up at (5/2) mu g / R until v = R w:
//   t_roll = 2 v0 / (7 mu g),  v_roll = 5 v0 / 7   (2%).
TEST(SlipToRoll, TimeAndSpeedOfPureRolling) {
  const ScopedThreads one_thread(1);
  const double v0 = 0.2, mu = 0.3;
  PlaneScene sc = sphere_on_plane({0.5, mu, 0.0}, RollingModel::none, {v0, 0.0, 0.0}, {}, v0);
  auto& p = sc.state.particles;
  // slip velocity at the contact point: v_x - c w_y with c = R - delta/2 (PHYSICS.md vtr)
  auto slip = [&] { return p.v[0].x - (p.radius[0] - 0.5 * (p.radius[0] - p.x[0].z)) * p.w[0].y; };
  double last = slip(), t_roll = -1.0;
  for (int k = 0; k < 20000 && t_roll < 0.0; ++k) {
    step(sc.model, sc.state);
    const double now = slip();
    if (now <= 0.0) t_roll = sc.state.time - sc.model.dt * now / (now - last);
    last = now;
  }
  const double t_expected = 2.0 * v0 / (7.0 * mu * standard_gravity);
  ASSERT_GT(t_roll, 0.0) << "never reached pure rolling";
  EXPECT_NEAR(t_roll, t_expected, 0.02 * t_expected);
  EXPECT_NEAR(p.v[0].x, 5.0 * v0 / 7.0, 0.02 * 5.0 * v0 / 7.0);
  // and it keeps rolling at that speed (no rolling resistance): 1% after as long again
  run_steps(sc.model, sc.state, static_cast<std::int64_t>(t_expected / sc.model.dt));
  EXPECT_NEAR(p.v[0].x, 5.0 * v0 / 7.0, 0.01 * 5.0 * v0 / 7.0);
  EXPECT_NEAR(p.v[0].x, p.radius[0] * p.w[0].y, 0.01 * p.v[0].x);
}

// CDT rolling resistance (thesis eq. 20): torque -mu_r R k_n delta w/|w| with k_n delta = m g
// at rest; rolling without slip, m a = F, I a / R = -F R - mu_r R m g  =>  a = -5 mu_r g / 7 (2%).
TEST(RollingResistance, CdtDecelerationIsFiveSeventhsMuRG) {
  const ScopedThreads one_thread(1);
  const double v0 = 0.2, mu = 0.5, mu_r = 0.1;
  const double c = radius;  // w = v / R: starts rolling
  PlaneScene sc = sphere_on_plane({0.5, mu, mu_r}, RollingModel::cdt, {v0, 0.0, 0.0}, {0.0, v0 / c, 0.0}, v0);
  auto& p = sc.state.particles;
  const double a_expected = 5.0 * mu_r * standard_gravity / 7.0;
  // skip the first few ms (the tangential spring loads), then measure over 0.1 s
  run_steps(sc.model, sc.state, static_cast<std::int64_t>(0.005 / sc.model.dt));
  const double t0 = sc.state.time, v_start = p.v[0].x;
  run_steps(sc.model, sc.state, static_cast<std::int64_t>(0.1 / sc.model.dt));
  const double a = (v_start - p.v[0].x) / (sc.state.time - t0);
  EXPECT_NEAR(a, a_expected, 0.02 * a_expected);
  EXPECT_NEAR(p.v[0].x, p.radius[0] * p.w[0].y, 0.01 * p.v[0].x) << "should still roll without slip";
}

// EPSD2 rolling spring in a scene: a sphere resting on a frictionless plane (mu = 0: no
// tangential force, so the rolling torque is the only torque), set spinning about y.
namespace {

// 1/G* = 2(2-nu_i)(1+nu_i)/Y_i + 2(2-nu_j)(1+nu_j)/Y_j, wall of the same material.
double soft_wall_g_star() {
  const Material m = soft();
  return 1.0 / (4.0 * (2.0 - m.poisson_ratio) * (1.0 + m.poisson_ratio) / m.youngs_modulus);
}

}  // namespace

// Elastic part: M += k_r w_r dt with k_r = k_t R*^2, k_t = 8 G* sqrt(R* delta) (R* = R for a
// wall), so the torque is -k_r theta, theta the rotation since the contact began (1%).
TEST(RollingResistance, Epsd2SpringTorqueGrowsAtKtRSquared) {
  const ScopedThreads one_thread(1);
  const double mu_r = 0.2, w0 = 1e-3;  // amplitude w0 / sqrt(k_r / I) stays far below the cap
  PlaneScene sc = sphere_on_plane({0.5, 0.0, mu_r}, RollingModel::epsd2, {}, {0.0, w0, 0.0}, 0.1);
  auto& p = sc.state.particles;
  const double dt = sc.model.dt;
  double theta = 0.0, max_torque = 0.0;
  for (int k = 0; k < 60; ++k) {
    step(sc.model, sc.state);
    // the force call saw the half-kicked w: w_half = w - (dt/2) T / I
    const double w_half = p.w[0].y - 0.5 * dt * p.t[0].y * p.inv_inertia[0];
    theta += w_half * dt;
    const double delta = p.radius[0] - p.x[0].z;
    const double k_r = 8.0 * soft_wall_g_star() * std::sqrt(radius * delta) * radius * radius;
    EXPECT_NEAR(p.t[0].y, -k_r * theta, 0.01 * k_r * std::abs(theta))
        << "step " << k << " (an offset of k_r w0 dt: the first force call of the run advanced the history)";
    EXPECT_NEAR(p.t[0].x, 0.0, 1e-12 * k_r * std::abs(theta));
    max_torque = std::max(max_torque, std::abs(p.t[0].y));
  }
  EXPECT_LT(max_torque, 0.5 * mu_r * radius * p.mass[0] * standard_gravity) << "should have stayed elastic";
}

// Plastic part: |M| capped at mu_r R* |F_n|; the spin then decays at mu_r R m g / I (2%).
TEST(RollingResistance, Epsd2TorqueCapsAtMuRRFn) {
  const ScopedThreads one_thread(1);
  const double mu_r = 0.2, w0 = 10.0;
  PlaneScene sc = sphere_on_plane({0.5, 0.0, mu_r}, RollingModel::epsd2, {}, {0.0, w0, 0.0}, 0.1);
  auto& p = sc.state.particles;
  run_steps(sc.model, sc.state, 20);  // mobilise the spring
  for (int k = 0; k < 50; ++k) {
    step(sc.model, sc.state);
    const double fn = std::abs(sc.state.wall_loads[0].force.z);  // mu = 0: the wall load is F_n
    EXPECT_NEAR(std::abs(p.t[0].y), mu_r * radius * fn, 1e-9 * mu_r * radius * fn) << "step " << k;
  }
  const double t0 = sc.state.time, w_start = p.w[0].y;
  run_steps(sc.model, sc.state, static_cast<std::int64_t>(0.005 / sc.model.dt));
  const double decay = (w_start - p.w[0].y) / (sc.state.time - t0);
  const double expected = mu_r * radius * p.mass[0] * standard_gravity * p.inv_inertia[0];
  EXPECT_NEAR(decay, expected, 0.02 * expected);
}
