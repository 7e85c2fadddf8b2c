// Velocity Verlet (PHYSICS.md "Time integration"): under a constant force and torque it is
// exact, x(t) = x0 + v0 t + (F / 2m) t^2, v(t) = v0 + (F/m) t, w(t) = w0 + (T/I) t.
#include <gtest/gtest.h>
#include <omp.h>

#include "grancal/integrate/verlet.hpp"

using namespace grancal;

TEST(Verlet, FreeFlightUnderConstantForceIsExact) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);  // two particles: fork/join of the parallel loops would dominate
  ParticleStore p;
  const Vec3 x0{0.1, -0.2, 0.3}, v0{1.0, 0.5, -2.0}, w0{0.0, 3.0, 0.0};
  p.add(0, 1e-3, 2500.0, x0, v0, w0);
  p.add(0, 2e-3, 1000.0, {}, {}, {});
  const Vec3 force{0.0, 2e-5, -9.81 * p.mass[0]}, torque{1e-9, 0.0, 0.0};
  const double dt = 1e-4;
  const std::vector<Vec3> no_reference;
  for (int n = 1; n <= 1000; ++n) {
    p.f[0] = force;  // the force evaluation of each step
    p.t[0] = torque;
    verlet_kick_drift(p, dt, no_reference);
    p.f[0] = force;
    p.t[0] = torque;
    verlet_kick(p, dt);
  }
  const double t = 1000 * dt;
  const Vec3 a = force * p.inv_mass[0];
  const Vec3 x = x0 + v0 * t + a * (0.5 * t * t);
  EXPECT_LT(norm(p.x[0] - x), 1e-12 * norm(x));
  EXPECT_LT(norm(p.v[0] - (v0 + a * t)), 1e-12 * norm(v0 + a * t));
  const Vec3 w = w0 + torque * (p.inv_inertia[0] * t);
  EXPECT_LT(norm(p.w[0] - w), 1e-12 * norm(w));
  EXPECT_EQ(p.x[1], Vec3{}) << "no force, no motion";
  omp_set_num_threads(threads);
}

TEST(Verlet, KickDriftReportsLargestDisplacementFromReference) {
  ParticleStore p;
  p.add(0, 1e-3, 1000.0, {}, {1.0, 0.0, 0.0});
  p.add(0, 1e-3, 1000.0, {1.0, 0.0, 0.0}, {0.0, 0.0, 3.0});
  const std::vector<Vec3> reference = p.x;
  // v is unchanged by the half kick (zero force): displacement dt v
  const double d2 = verlet_kick_drift(p, 0.01, reference);
  EXPECT_NEAR(d2, 0.03 * 0.03, 1e-15);
  EXPECT_GT(verlet_kick_drift(p, 0.01, {}), 1e100) << "no reference: force a rebuild";
}
