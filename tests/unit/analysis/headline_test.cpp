// The headline rule (headline.hpp) on series whose right answer is known by construction.
#include "grancal/analysis/headline.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <numeric>
#include <vector>

#include "grancal/core/error.hpp"
#include "grancal/core/random.hpp"

namespace grancal::analysis {
namespace {

struct Series {
  std::vector<double> t, x;
  void add(double value) {
    t.push_back(0.01 * static_cast<double>(t.size()));
    x.push_back(value);
  }
};

double mean_of(const std::vector<double>& x, std::size_t from) {
  return std::accumulate(x.begin() + static_cast<long>(from), x.end(), 0.0) / static_cast<double>(x.size() - from);
}

// The case: a smooth rise from the flat bed over 60 % of the series (longer than
// the n/2 that MSER may cut), then a plateau at 47.5 deg with 0.3 deg white noise. The
// plain mean (about 38 deg) averages the rise in; the headline must not.
TEST(Headline, LongRiseIsNeverAveragedIn) {
  Random rng(3);
  Series s;
  for (int i = 0; i < 120; ++i) s.add(47.5 * i / 120.0);
  for (int i = 0; i < 80; ++i) s.add(47.5 + rng.normal(0, 0.3));
  ASSERT_LT(mean_of(s.x, 0), 40.0);
  const HeadlineAngle h = headline_angle(s.t, s.x);
  EXPECT_EQ(h.rule, WindowRule::steady) << h.note;
  EXPECT_TRUE(h.steady);
  EXPECT_GE(h.from_index, 118u);  // the rise reaches the plateau's mean at i = 120 (noise: +-2 samples)
  EXPECT_NEAR(h.from_s, s.t[h.from_index], 0.0);
  EXPECT_DOUBLE_EQ(h.to_s, s.t.back());
  EXPECT_EQ(h.stats.samples, s.x.size() - h.from_index);
  // the window's mean, and within 4 standard errors (0.3 / sqrt(80) = 0.034) of 47.5
  EXPECT_DOUBLE_EQ(h.stats.mean, mean_of(s.x, h.from_index));
  EXPECT_NEAR(h.stats.mean, 47.5, 4 * 0.3 / std::sqrt(80.0));
  EXPECT_TRUE(std::isnan(h.first_avalanche_s));
}

// Slumping: the angle rises from 20 deg to 40, then avalanches by 8 deg every 25 samples.
// The first avalanche starts at the top of the rise (i = 60, t = 0.6 s); the window starts
// there or later, and its mean is the sawtooth's (36 deg over whole periods).
TEST(Headline, SlumpingWindowStartsAtTheFirstAvalanche) {
  Series s;
  for (int i = 0; i <= 60; ++i) s.add(20.0 + 20.0 * i / 60.0);
  for (int i = 0; i < 200; ++i) s.add(32.0 + 8.0 * (i % 25) / 24.0);  // 8 whole periods
  const HeadlineAngle h = headline_angle(s.t, s.x);
  EXPECT_NEAR(h.first_avalanche_s, 0.60, 1e-12);
  EXPECT_NEAR(h.rise_end_s, 0.60, 1e-12);
  EXPECT_DOUBLE_EQ(h.first_avalanche_deg, 40.0);  // the top of the rise
  EXPECT_GE(h.from_s, 0.60 - 1e-12);
  EXPECT_NE(h.rule, WindowRule::insufficient_data);
  EXPECT_NEAR(h.stats.mean, 36.0, 0.5);  // a partial period at the start moves it by < 8 * 25 / 200 / 2
}

// A series that drifts by 5 deg after the first avalanche never tests steady: the window
// is the first avalanche + settle_window_s, to the end.
TEST(Headline, DriftingSeriesUsesFirstAvalanchePlusSettle) {
  Series s;
  for (int i = 0; i <= 50; ++i) s.add(40.0 * i / 50.0);
  s.add(35.0);  // first avalanche: from i = 50 (t = 0.50 s), a fall of 5 deg
  for (int i = 0; i < 150; ++i) s.add(35.0 + 5.0 * i / 150.0);  // steady climb: drift
  HeadlineSettings cfg;
  cfg.settle_window_s = 0.1;
  const HeadlineAngle h = headline_angle(s.t, s.x, cfg);
  EXPECT_EQ(h.rule, WindowRule::first_avalanche_plus_settle) << h.note;
  EXPECT_FALSE(h.steady);
  EXPECT_NEAR(h.first_avalanche_s, 0.50, 1e-12);
  EXPECT_EQ(h.from_index, 60u);  // t = 0.60 s
  EXPECT_DOUBLE_EQ(h.stats.mean, mean_of(s.x, 60));
}

// A fall early in the rise (the settled bed adjusting at 12 deg) is not the bed failing:
// the first avalanche must start at the plateau level (mean - 2 std of the last quarter).
TEST(Headline, EarlyFallInTheRiseIsNotTheFirstAvalanche) {
  Random rng(5);
  Series s;
  s.add(10.0);
  s.add(12.0);
  s.add(6.0);  // a 6-deg fall from 12 deg
  for (int i = 1; i <= 60; ++i) s.add(6.0 + 29.0 * i / 60.0);  // the rise to 35 deg
  for (int i = 0; i < 100; ++i) s.add(35.0 + rng.normal(0, 0.3));
  const HeadlineAngle h = headline_angle(s.t, s.x);
  EXPECT_TRUE(std::isnan(h.first_avalanche_s)) << h.first_avalanche_s;
  EXPECT_GE(h.rise_end_s, s.t[3 + 55]);  // 35 - 2 x 0.3 is reached at i = 58 of the rise
  EXPECT_GE(h.from_s, h.rise_end_s);
  EXPECT_NEAR(h.stats.mean, 35.0, 0.15);
}

TEST(Headline, TooFewSamplesAreInsufficientData) {
  Series s;
  for (int i = 0; i < 6; ++i) s.add(40.0 + 0.1 * i);
  const HeadlineAngle h = headline_angle(s.t, s.x);
  EXPECT_EQ(h.rule, WindowRule::insufficient_data);
  EXPECT_FALSE(h.steady);
  EXPECT_FALSE(h.converged);
  EXPECT_NE(h.note.find("insufficient data"), std::string::npos) << h.note;
  EXPECT_GT(h.stats.samples, 0u);
  EXPECT_THROW(headline_angle(std::vector<double>{}, std::vector<double>{}), Error);
  EXPECT_THROW(headline_angle(std::vector<double>{0.0}, std::vector<double>{}), Error);
}

TEST(Headline, GivenStartTimeAveragesEverySampleFromIt) {
  Random rng(8);
  Series s;
  for (int i = 0; i < 100; ++i) s.add(41.0 + rng.normal(0, 0.5));
  HeadlineSettings cfg;
  cfg.from_s = 0.305;  // between samples: the first at or after it is i = 31
  const HeadlineAngle h = headline_angle(s.t, s.x, cfg);
  EXPECT_EQ(h.rule, WindowRule::from_time);
  EXPECT_EQ(h.from_index, 31u);
  EXPECT_EQ(h.stats.samples, 69u);
  EXPECT_DOUBLE_EQ(h.stats.mean, mean_of(s.x, 31));
}

// converged: steady and the standard error at most the target. White noise of sigma 0.5
// over 400 samples: stderr ~ 0.025 deg.
TEST(Headline, ConvergedNeedsSteadyAndTheTarget) {
  Random rng(11);
  Series s;
  for (int i = 0; i < 400; ++i) s.add(41.0 + rng.normal(0, 0.5));
  HeadlineSettings cfg;
  cfg.target_stderr_deg = 0.05;
  HeadlineAngle h = headline_angle(s.t, s.x, cfg);
  EXPECT_TRUE(h.steady) << h.note;
  EXPECT_LE(h.stats.stderr_mean, 0.05);
  EXPECT_TRUE(h.converged);
  cfg.target_stderr_deg = 0.001;
  EXPECT_FALSE(headline_angle(s.t, s.x, cfg).converged);
  cfg.target_stderr_deg = 0.0;  // no target: never converged
  EXPECT_FALSE(headline_angle(s.t, s.x, cfg).converged);
}

// The sugar drum's slipping set at 10 rpm (examples/sugar-calibration.toml's set 1, rolling
// 0.96, sliding 0.16; 2026-12-22), shape and scale: tilted to 40.7 deg, the bed slides back to
// 13 deg, comes up to 23 deg by 0.4 s and then slides on the wall as one block, its angle still
// to 1e-6 deg (a slow wave of that size). Its window holds no complete cycle, so with the
// cycles alone it never converged (the run went its full 2 s). A still angle needs no cycles;
// the same shape swinging by 0.5 deg still does.
Series slipping_bed(double hold_amplitude_deg) {
  Series s;
  const double pi = std::acos(-1.0);
  for (int i = 0; i <= 100; ++i) {
    const double t = 0.01 * i;
    double a = 22.994389 + hold_amplitude_deg * std::sin(2 * pi * (t - 0.4) / 1.5);
    if (t < 0.1) a = 40.7 - (40.7 - 18.6) * t / 0.1;  // the slide back from the tilt
    else if (t < 0.2) a = 18.6 - 5.4 * (t - 0.1) / 0.1;
    else if (t < 0.4) a = 13.2 + (a - 13.2) * (t - 0.2) / 0.2;
    s.add(a);
  }
  return s;
}

TEST(Headline, AStillAngleConvergesWithoutCyclesASwingingOneDoesNot) {
  HeadlineSettings cfg;
  cfg.target_stderr_deg = 0.5;
  const Series still = slipping_bed(1e-6);
  const HeadlineAngle h = headline_angle(still.t, still.x, cfg);
  EXPECT_TRUE(h.steady) << h.note;
  EXPECT_LT(h.stats.cycles, cfg.min_cycles);
  EXPECT_LE(h.stats.std, cfg.still_std_deg);
  EXPECT_NEAR(h.stats.mean, 22.994389, 1e-5);
  EXPECT_TRUE(h.converged);
  cfg.still_std_deg = 0;  // the cycles alone: as before
  EXPECT_FALSE(headline_angle(still.t, still.x, cfg).converged);
  cfg.still_std_deg = HeadlineSettings{}.still_std_deg;
  const Series swinging = slipping_bed(0.5);
  const HeadlineAngle w = headline_angle(swinging.t, swinging.x, cfg);
  EXPECT_TRUE(w.steady) << w.note;  // steady and its error within the target: only the cycles hold it
  EXPECT_LE(w.stats.stderr_mean, cfg.target_stderr_deg);
  EXPECT_LT(w.stats.cycles, cfg.min_cycles);
  EXPECT_GT(w.stats.std, cfg.still_std_deg);
  EXPECT_FALSE(w.converged) << w.note;
}

// The sugar drum (examples/sugar-drum.toml) turned from rest at 10 rpm: its line-fit angle
// every 0.01 s over the first 1.02 s (validation/ladder, 2026-12-20). The bed has risen to
// 51.3 deg and only begun to fall (2.5 deg from the top): it has not failed yet, but the
// samples near the top test steady and their standard error is below 0.5 deg. The run
// stopped there before the early stop waited for the first avalanche.
const double sugar_10rpm_rise[] = {
    0.23,  0.16,  0.65,  1.17,  1.69,  2.25,  2.79,  3.33,  3.86,  4.86,  5.42,  6.50,  7.00,  7.49,  7.95,
    8.40,  8.91,  9.48,  10.10, 10.70, 11.74, 12.26, 12.75, 13.23, 13.72, 14.25, 14.80, 15.38, 15.93, 16.97,
    17.50, 18.00, 18.49, 19.01, 19.53, 20.08, 20.64, 21.20, 22.82, 23.35, 23.87, 24.40, 24.97, 25.52, 26.56,
    27.06, 27.58, 28.12, 28.05, 28.58, 29.10, 30.18, 30.76, 31.31, 31.85, 32.39, 32.92, 33.49, 34.62, 35.19,
    35.74, 36.28, 36.82, 37.36, 38.49, 39.08, 39.69, 40.28, 40.95, 41.64, 42.27, 43.52, 44.13, 44.76, 44.98,
    45.64, 46.24, 47.42, 48.13, 48.46, 48.91, 49.12, 49.46, 49.70, 49.77, 50.01, 50.09, 50.14, 50.55, 50.68,
    50.97, 51.08, 51.17, 51.19, 51.28, 51.14, 50.97, 50.36, 49.82, 49.63, 49.83, 49.39, 48.81};

TEST(HeadlineEarlyStop, FromRestNotBeforeTheFirstAvalanche) {
  HeadlineSettings cfg;
  cfg.target_stderr_deg = 0.5;
  Series s;
  for (double x : sugar_10rpm_rise) s.add(x);
  // Before the cycles and the window's error, 21 samples near the top of this rise tested
  // steady at 0.24 deg and stopped the run. They hold no complete swing: not converged now.
  const HeadlineAngle top = headline_angle(s.t, s.x, cfg);
  EXPECT_TRUE(top.steady) << top.note;
  EXPECT_TRUE(std::isnan(top.first_avalanche_s));
  EXPECT_LT(top.stats.cycles, 2u);
  EXPECT_GE(top.stats.stderr_mean, top.stats.std);  // known no better than its std
  EXPECT_FALSE(top.converged) << top.note;
  EXPECT_FALSE(early_stop_due(top, false));
  // and the avalanche alone refuses a converged window from rest before the bed has failed
  HeadlineAngle no_avalanche = top;
  no_avalanche.converged = true;
  EXPECT_FALSE(early_stop_due(no_avalanche, true));
  EXPECT_TRUE(early_stop_due(no_avalanche, false));  // a flowing bed would stop here
  // the bed fails: down to 45.5 deg in 0.05 s, then flows at 45.5 +- 0.3
  Random rng(5);
  for (int i = 1; i <= 5; ++i) s.add(48.81 - 3.31 * i / 5.0);
  for (int i = 0; i < 60; ++i) s.add(45.5 + rng.normal(0, 0.3));
  const HeadlineAngle after = headline_angle(s.t, s.x, cfg);
  ASSERT_TRUE(std::isfinite(after.first_avalanche_s)) << after.note;
  EXPECT_GT(after.first_avalanche_s, 0.9);
  ASSERT_TRUE(after.converged) << after.note;
  EXPECT_TRUE(early_stop_due(after, true)) << after.note;
  EXPECT_GE(after.from_s, 1.07 - 1e-9);  // the window starts after the fall (it ends at 1.07 s)
  EXPECT_NEAR(after.stats.mean, 45.5, 0.3);
  HeadlineAngle unsure = after;
  unsure.converged = false;
  EXPECT_FALSE(early_stop_due(unsure, true));
  EXPECT_FALSE(early_stop_due(unsure, false));
}

TEST(Headline, RuleNamesAreTheOutputNames) {
  EXPECT_EQ(to_string(WindowRule::steady), "steady");
  EXPECT_EQ(to_string(WindowRule::first_avalanche_plus_settle), "first_avalanche_plus_settle");
  EXPECT_EQ(to_string(WindowRule::insufficient_data), "insufficient_data");
}

}  // namespace
}  // namespace grancal::analysis
