// Timestep rules (PHYSICS.md "Timestep"): Rayleigh time, Hertz contact time, refusal and force.
#include <gtest/gtest.h>

#include <cmath>

#include "error_text.hpp"
#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"
#include "grancal/model/timestep.hpp"

using namespace grancal;
using grancal::testing::mentions;
using grancal::testing::thrown_message;

namespace {

const Material sugar{"sugar", 1570.0, 4.5e8, 0.252, false};
const Material wall{"wall", 0.0, 4.5e8, 0.252, true};
constexpr double radius = 0.53e-3;

Model sugar_model(double dt) {
  SceneSpec s;
  s.materials = {sugar, wall};
  s.pairs = {{0, 0, {0.16, 0.5, 0.1}}, {0, 1, {0.16, 0.5, 0.1}}};
  s.dt = dt;
  return compile_model(s);
}

double sugar_mass() { return 1570.0 * 4.0 / 3.0 * pi * radius * radius * radius; }

}  // namespace

// t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = Y / (2 (1 + nu))  (thesis eqs. 21, 22)
TEST(Timestep, RayleighTime) {
  const double g = 4.5e8 / (2.0 * 1.252);
  const double expected = pi * radius * std::sqrt(1570.0 / g) / (0.1631 * 0.252 + 0.8766);
  EXPECT_NEAR(rayleigh_time(sugar, radius), expected, 1e-12 * expected);
  EXPECT_NEAR(rayleigh_time(sugar, radius), 5.3627e-6, 0.0001e-6);  // evaluated by hand (Python) for the thesis sugar
  EXPECT_NEAR(rayleigh_time(sugar, 2.0 * radius), 2.0 * expected, 1e-12 * expected) << "linear in R";
}

// t_c = 2.87 (m*^2 / (R* Y*^2 u))^(1/5)
TEST(Timestep, HertzContactTime) {
  const double t = hertz_contact_time(1e-3, 1e-3, 1e9, 1.0);
  EXPECT_NEAR(t, 2.87 * std::pow(1e-6 / (1e-3 * 1e18), 0.2), 1e-15);
  EXPECT_NEAR(hertz_contact_time(1e-3, 1e-3, 1e9, 32.0), t / 2.0, 1e-12 * t) << "u^(-1/5)";
}

TEST(Timestep, AssessUsesShortestContact) {
  const Model m = sugar_model(1e-7);
  const TimestepReport r = assess_timestep(m, {radius, 0.0}, 0.5);
  EXPECT_NEAR(r.rayleigh_time, rayleigh_time(sugar, radius), 1e-18);
  const double y_star = m.pairs(0, 0).y_star, ms = sugar_mass();
  // particle-particle (m* = m/2, R* = R/2) is shorter than the wall contact (m* = m, R* = R)
  const double t_pp = hertz_contact_time(ms / 2.0, radius / 2.0, y_star, 0.5);
  EXPECT_LT(t_pp, hertz_contact_time(ms, radius, y_star, 0.5));
  EXPECT_NEAR(r.contact_time, t_pp, 1e-12 * t_pp);
  EXPECT_NEAR(r.recommended_dt(), std::min(0.2 * r.rayleigh_time, t_pp / 50.0), 1e-20);
  EXPECT_NEAR(r.steps_per_contact(), t_pp / 1e-7, 1e-9);
  EXPECT_FALSE(r.describe().empty());
}

TEST(Timestep, AcceptsRecommended) {
  const Model probe = sugar_model(1e-7);
  const double dt = assess_timestep(probe, {radius, 0.0}, 0.5).recommended_dt();
  EXPECT_NO_THROW(enforce_timestep(assess_timestep(sugar_model(dt), {radius, 0.0}, 0.5), false));
}

TEST(Timestep, RefusesAboveRayleighTime) {
  const TimestepReport r = assess_timestep(sugar_model(6e-6), {radius, 0.0}, 0.01);
  ASSERT_GT(r.dt, r.rayleigh_time);
  const std::string msg = thrown_message<Error>([&] { enforce_timestep(r, false); });
  EXPECT_TRUE(mentions(msg, "Rayleigh")) << msg;
  log::set_level(log::Level::quiet);
  EXPECT_NO_THROW(enforce_timestep(r, true)) << "forced: only a warning";
  log::set_level(log::Level::info);
}

TEST(Timestep, RefusesBelowTenStepsPerContact) {
  // 5 m/s: t_c ~ 17 us for sugar pairs; dt = 4 us < t_R = 5.35 us but only ~4 steps
  const TimestepReport r = assess_timestep(sugar_model(4e-6), {radius, 0.0}, 5.0);
  ASSERT_LT(r.dt, r.rayleigh_time);
  ASSERT_LT(r.steps_per_contact(), 10.0);
  const std::string msg = thrown_message<Error>([&] { enforce_timestep(r, false); });
  EXPECT_TRUE(mentions(msg, "steps per Hertz contact")) << msg;
  log::set_level(log::Level::quiet);
  EXPECT_NO_THROW(enforce_timestep(r, true));
  log::set_level(log::Level::info);
}

TEST(Timestep, NeedsParticlesAndSpeed) {
  const Model m = sugar_model(1e-7);
  EXPECT_THROW(assess_timestep(m, {0.0, 0.0}, 0.5), Error);
  EXPECT_THROW(assess_timestep(m, {radius, 0.0}, 0.0), ParameterError);
}
