// The dry run's arithmetic: steps from the case's times and timestep, particle-steps from the
// particle counts, wall time = particle-steps / the rate it measured.
#include "grancal/drum/dry_run.hpp"

#include <cmath>
#include <gtest/gtest.h>

#include "drum_test_util.hpp"
#include "grancal/spec/case.hpp"

namespace grancal::drum {
namespace {

TEST(DryRun, StepsParticleStepsAndWallTime) {
  const DrumSetup s = testing::small_setup();
  const RunEstimate e = estimate_run(s, false, false, 1, 0.2);
  const double dt = s.timestep.dt;
  EXPECT_EQ(e.placed, s.particle_count);
  // settling in stages (drum/settling.hpp): at 1/100 of the stiffness until max_time_s with
  // 10 dt, then at most 0.05 s at 1/10 (sqrt(10) dt) and 0.05 s at full stiffness (dt), and
  // the levelling's 0.02 s relaxation
  ASSERT_DOUBLE_EQ(s.spec.settling.stiffness_factor, 0.01);
  EXPECT_DOUBLE_EQ(e.settle_steps, std::ceil(s.spec.settling.max_time_s / (10.0 * dt)) + std::ceil(0.05 / (std::sqrt(10.0) * dt)) +
                                       std::ceil(0.05 / dt) + (s.level_to_target ? std::ceil(0.02 / dt) : 0.0));
  EXPECT_DOUBLE_EQ(e.rotate_steps, std::ceil(s.rotation_time / dt));
  EXPECT_DOUBLE_EQ(e.particle_steps, e.settle_steps * static_cast<double>(e.placed) +
                                         e.rotate_steps * static_cast<double>(e.rotating));
  EXPECT_GT(e.rate, 0.0);
  EXPECT_NEAR(e.wall_s, e.particle_steps / e.rate, 1e-9 * e.wall_s);
  EXPECT_EQ(e.threads, 1);
  // the rate is measured on the fill after a fall at the first settling stage, where it
  // packs (the loose placement touches almost nothing); each pair counts once, so a packed
  // bed with about six neighbours per particle holds about 3 contacts per particle
  EXPECT_GT(e.fall_wall_s, 0.0);
  EXPECT_GT(e.contacts_per_particle, 1.5);
  EXPECT_LE(e.contacts_per_particle, 4.0);
  const RunEstimate counted = estimate_run(s, false, false, 1, 0.0);  // no measurement
  EXPECT_EQ(counted.particle_steps, e.particle_steps);
  EXPECT_EQ(counted.rate, 0.0);
  // from a bed: no settling; settle only: no rotation
  EXPECT_EQ(estimate_run(s, true, false, 1, 0.05).settle_steps, 0.0);
  EXPECT_EQ(estimate_run(s, false, true, 1, 0.05).rotate_steps, 0.0);
}

}  // namespace
}  // namespace grancal::drum
