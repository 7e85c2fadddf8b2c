// The step as a whole: free flight under gravity, energies, health check, contact counting,
// and the contact history at the first force evaluation.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <limits>
#include <string>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/sim/step.hpp"

using namespace grancal;

namespace {

SceneSpec scene(double dt, bool with_plane) {
  SceneSpec s;
  s.materials = {{"glass", 2500.0, 1e7, 0.25, false}, {"wall", 0.0, 1e7, 0.25, true}};
  s.pairs = {{0, 0, {0.5, 0.5, 0.1}}, {0, 1, {0.5, 0.5, 0.1}}};
  s.dt = dt;
  s.neighbor.skin = 1e-3;
  if (with_plane) s.planes.push_back(PlaneWall{{}, {0.0, 0.0, 1.0}, 1, {}});
  return s;
}

}  // namespace

// Velocity Verlet is exact under the constant force m g: x(t) = x0 + v0 t + g t^2 / 2.
TEST(Step, FreeFallIsExact) {
  // two particles: one thread, the fork/join of three parallel regions per step would dominate
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const Model m = compile_model(scene(1e-4, false));
  State s;
  const Vec3 x0{0.0, 0.0, 1.0}, v0{0.5, 0.0, 2.0};
  s.particles.add(0, 5e-3, 2500.0, x0, v0);
  s.particles.add(0, 5e-3, 2500.0, {1.0, 0.0, 1.0});
  run_steps(m, s, 2000);
  const double t = 2000 * 1e-4;
  EXPECT_NEAR(s.time, t, 1e-12);
  EXPECT_EQ(s.step, 2000);
  const Vec3 x = x0 + v0 * t + m.gravity * (0.5 * t * t);
  const int i = s.particles.id[0] == 0 ? 0 : 1;  // arrays may be re-sorted
  EXPECT_LT(norm(s.particles.x[i] - x), 1e-12);
  EXPECT_LT(norm(s.particles.v[i] - (v0 + m.gravity * t)), 1e-12);
  EXPECT_EQ(s.contact_count(), 0);
  omp_set_num_threads(threads);
}

// E_t = sum m v^2 / 2, E_r = sum I w^2 / 2 with I = (2/5) m R^2.
TEST(Step, KineticEnergies) {
  ParticleStore p;
  p.add(0, 1e-3, 1000.0, {}, {1.0, 2.0, 2.0}, {0.0, 0.0, 10.0});
  const double m = 1000.0 * 4.0 / 3.0 * pi * 1e-9;
  EXPECT_NEAR(translational_energy(p), 0.5 * m * 9.0, 1e-12 * m);
  EXPECT_NEAR(rotational_energy(p), 0.5 * 0.4 * m * 1e-6 * 100.0, 1e-12 * m * 1e-4);
}

TEST(Step, HealthCheckNamesTheParticle) {
  State s;
  s.particles.add(0, 1e-3, 1000.0, {});
  s.particles.add(0, 1e-3, 1000.0, {});
  s.particles.x[1].y = std::numeric_limits<double>::quiet_NaN();  // a blow-up during a run
  try {
    check_health(s);
    FAIL() << "should have thrown";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("particle id 1"), std::string::npos) << e.what();
  }
}

TEST(Step, ContactsAreCounted) {
  const Model m = compile_model(scene(1e-6, true));
  State s;
  s.particles.add(0, 5e-3, 2500.0, {0.0, 0.0, 4.99e-3});    // on the plane
  s.particles.add(0, 5e-3, 2500.0, {0.0, 0.0, 14.98e-3});  // on the first
  s.particles.add(0, 5e-3, 2500.0, {0.1, 0.0, 0.1});        // alone
  step(m, s);
  EXPECT_EQ(s.pairs.contacts(), 1);
  EXPECT_EQ(s.contact_count(), 2);
  // adding a particle by hand marks the lists dirty; the next step rebuilds them
  s.particles.add(0, 5e-3, 2500.0, {0.1, 0.0, 0.1095});
  s.particles_changed();
  const auto builds = s.neighbor.builds;
  step(m, s);
  EXPECT_GT(s.neighbor.builds, builds);
  EXPECT_EQ(s.pairs.contacts(), 2);
}

// PHYSICS.md: the history "is created at zero when a contact starts". A sphere pressed into a
// plane and sliding at u (no spin, far below the Coulomb cap): after one step the tangential
// spring holds one increment, s = vtr dt with vtr the (half-kicked) sliding speed, ~ u dt.
// The first force evaluation of a run (forces at t = 0, before the first drift) must not add
// an increment of its own (LIGGGHTS skips history updates during setup).
TEST(Step, FirstForceEvaluationDoesNotAdvanceHistory) {
  SceneSpec spec = scene(1e-6, true);
  spec.pairs[1].coefficients.mu = 100.0;
  spec.gravity = {};
  const Model m = compile_model(spec);
  State s;
  const double u = 0.01;
  s.particles.add(0, 5e-3, 2500.0, {0.0, 0.0, 5e-3 - 1e-5}, {u, 0.0, 0.0});
  step(m, s);
  ASSERT_EQ(s.wall_touching.size(), 1u);
  ASSERT_EQ(s.wall_touching[0], 1);
  const double s_x = s.wall_history[0].shear.x;
  EXPECT_NEAR(s_x, u * m.dt, 0.01 * u * m.dt) << "expected one increment u dt, got " << s_x / (u * m.dt);
}
