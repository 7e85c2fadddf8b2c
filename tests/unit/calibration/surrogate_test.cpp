#include "grancal/calibration/surrogate.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "grancal/calibration/design.hpp"
#include "grancal/core/error.hpp"
#include "slipping_drum.hpp"

namespace grancal::calibration {
namespace {

using testing::simulate;
using testing::slipping_drum_angle;

std::vector<SimulatedValue> lhs_runs(int n, const std::vector<double>& speeds, double noise, std::uint64_t seed) {
  std::vector<Factor> f = {{"mu_r", {}, 0.0, 1.0}, {"mu", {}, 0.0, 1.0}};
  Random rng(seed);
  std::vector<SimulatedValue> out;
  int run = 0;
  for (const DesignPoint& p : latin_hypercube(f, n, seed))
    for (double rpm : speeds) out.push_back(simulate(p.values, rpm, noise, rng, ++run));
  return out;
}

// Through noise-free smooth data (no slipping run), the surrogate is one GP: it reproduces a
// training value to within its noise and is far less sure away from the data.
TEST(RegimeSurrogate, WithoutSlippingRunsInterpolatesTheRuns) {
  std::vector<SimulatedValue> runs;
  int run = 0;
  Random rng(1);
  for (double mu_r : {0.0, 0.5, 1.0})
    for (double mu : {0.5, 0.75, 1.0}) runs.push_back(simulate({mu_r, mu}, 30, 1e-3, rng, ++run));
  RegimeSurrogate s;
  s.fit(runs, 1);
  EXPECT_EQ(s.slipping_runs(), 0);
  const SurrogatePrediction p = s.predict({0.5, 0.75}, {{30, 0}});
  EXPECT_NEAR(p.mean(0), slipping_drum_angle(0.5, 0.75, 30), 0.05);
  EXPECT_DOUBLE_EQ(p.slipping(0), 0.0);
  const SurrogatePrediction far = s.predict({0.25, 0.6}, {{30, 0}});
  EXPECT_GT(far.covariance(0, 0), p.covariance(0, 0));
}

// Across the slipping onset the mixture keeps the step: on either side, one cell away from
// the onset, the prediction is that side's angle within 1.5 deg, where a single smooth GP
// through the same runs would average the two (the step is 8-20 deg).
TEST(RegimeSurrogate, KeepsTheSlippingStep) {
  const std::vector<SimulatedValue> runs = lhs_runs(30, {30}, 0.3, 4);
  RegimeSurrogate s;
  s.fit(runs, 1);
  ASSERT_GT(s.slipping_runs(), 3);
  for (double mu_r : {0.3, 0.7}) {
    const double onset = testing::slip_onset(mu_r);
    for (double mu : {onset - 0.08, onset + 0.12}) {
      const SurrogatePrediction p = s.predict({mu_r, mu}, {{30, 0}});
      EXPECT_NEAR(p.mean(0), slipping_drum_angle(mu_r, mu, 30), 1.5) << "mu_r " << mu_r << " mu " << mu;
      EXPECT_EQ(p.slipping(0) > 0.5, testing::slips(mu, mu_r)) << "mu_r " << mu_r << " mu " << mu;
    }
  }
}

// Runs placed as a sequential design places them for a truth in the slipping corner: all
// near the onset, none at high sliding friction. Far from every run on the rolling side the
// classifier follows the labels' linear trend and reads rolling; a zero-mean classifier would
// revert there to the labels' mean (p = 0.59 here) and let the slipping branch's angle
// explain a low measured angle across most of the box (the quick drum's real twin, 2026-12-21).
TEST(RegimeSurrogate, FarOnTheRollingSideOfTheRunsReadsRolling) {
  std::vector<SimulatedValue> runs;
  int run = 0;
  Random rng(3);
  for (double mu_r : {0.0, 0.2, 0.4})
    for (double mu : {0.1, 0.15, 0.2, 0.25, 0.3, 0.35}) runs.push_back(simulate({mu_r, mu}, 30, 0.3, rng, ++run));
  RegimeSurrogate s;
  s.fit(runs, 1);
  ASSERT_GT(s.slipping_runs(), 3);
  ASSERT_LT(s.slipping_runs(), static_cast<int>(runs.size()));
  for (const std::vector<double>& far : {std::vector<double>{0.9, 0.8}, {0.5, 0.9}, {0.2, 0.8}}) {
    const SurrogatePrediction p = s.predict(far, {{30, 0}});
    EXPECT_LT(p.slipping(0), 0.05) << "mu_r " << far[0] << " mu " << far[1];
  }
  // and in the corner itself, below the onset, slipping
  EXPECT_GT(s.predict({0.1, 0.1}, {{30, 0}}).slipping(0), 0.9);
}

// Leave-one-out through the whole mixture has calibrated error bars: of 60 values, the share
// within 1.96 sd lies in [0.85, 1] (binomial 95 % range for p = 0.95 and n = 60 is 0.88-1.0,
// widened for the classifier's mistakes at the onset), within 1 sd in [0.5, 0.95].
TEST(RegimeSurrogate, LeaveOneOutErrorBarsAreCalibrated) {
  const std::vector<SimulatedValue> runs = lhs_runs(30, {20, 40}, 0.3, 9);
  RegimeSurrogate s;
  s.fit(runs, 1);
  const LooSummary loo = s.leave_one_out().at(0);
  EXPECT_EQ(loo.points, 60);
  EXPECT_GE(loo.within_95, 0.85);
  EXPECT_GE(loo.within_68, 0.5);
  EXPECT_LE(loo.within_68, 0.95);
  EXPECT_LE(loo.regime_misclassified, 6);
}

TEST(RegimeSurrogate, RefusesInconsistentValues) {
  RegimeSurrogate s;
  EXPECT_THROW(s.fit({}, 1), ParameterError);
  std::vector<SimulatedValue> runs = lhs_runs(4, {30}, 0.3, 1);
  runs[1].params.push_back(0.5);
  EXPECT_THROW(s.fit(runs, 1), ParameterError);
  runs = lhs_runs(4, {30}, 0.3, 1);
  runs[2].observable = 1;
  EXPECT_THROW(s.fit(runs, 1), ParameterError);
}

}  // namespace
}  // namespace grancal::calibration
