// The probe runs the engine on one impact; its figures must match the closed forms.
#include <gtest/gtest.h>

#include "grancal/probe/probe.hpp"

using namespace grancal;

// PHYSICS.md: without the clamp the model returns the set restitution, independent of speed;
// a quick integration of one sugar-on-sugar wall impact gives 0.15999 for e = 0.16 and a
// contact time of 35.5 us at 0.5 m/s.
TEST(Probe, SugarDefaultsMatchPhysicsNotes) {
  const ProbeReport r = run_probe(ProbeInput{});
  EXPECT_NEAR(r.wall.restitution, 0.16, 0.16 * 0.01);
  EXPECT_NEAR(r.wall.contact_time, 35.5e-6, 0.5e-6);
  EXPECT_NEAR(r.sphere.restitution, 0.16, 0.16 * 0.01);
  EXPECT_LT(r.sphere.momentum_error, 1e-10);
  EXPECT_GT(r.rayleigh_time, 0.0);
  EXPECT_LE(r.recommended_dt, 0.2 * r.rayleigh_time);
}

// PHYSICS.md: with the clamp F_n >= 0 the restitution is about 0.30 for e = 0.16.
TEST(Probe, LimitForceRaisesLowRestitution) {
  ProbeInput in;
  in.law.limit_force = true;
  const ImpactResult r = probe_wall_impact(in);
  EXPECT_NEAR(r.restitution, 0.30, 0.02);
}
