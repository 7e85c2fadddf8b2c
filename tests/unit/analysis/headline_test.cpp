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

TEST(Headline, RuleNamesAreTheOutputNames) {
  EXPECT_EQ(to_string(WindowRule::steady), "steady");
  EXPECT_EQ(to_string(WindowRule::first_avalanche_plus_settle), "first_avalanche_plus_settle");
  EXPECT_EQ(to_string(WindowRule::insufficient_data), "insufficient_data");
}

}  // namespace
}  // namespace grancal::analysis
