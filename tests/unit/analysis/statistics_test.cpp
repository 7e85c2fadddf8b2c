#include "grancal/analysis/statistics.hpp"

#include <cmath>
#include <gtest/gtest.h>
#include <span>
#include <vector>

#include "grancal/core/error.hpp"
#include "grancal/core/random.hpp"

namespace grancal::analysis {
namespace {

// AR(1) series x_i = a x_{i-1} + e_i: the standard error of the mean of n samples is
// sigma_x / sqrt(n) * sqrt((1 + a) / (1 - a)) for large n (integrated autocorrelation).
std::vector<double> ar1(std::size_t n, double a, double sigma_e, double mean, std::uint64_t seed) {
  Random rng(seed);
  std::vector<double> x(n);
  double v = 0;
  for (std::size_t i = 0; i < n; ++i) {
    v = a * v + rng.normal(0, sigma_e);
    x[i] = mean + v;
  }
  return x;
}

TEST(Statistics, UncorrelatedSeriesGivesNaiveStandardError) {
  const auto x = ar1(4096, 0.0, 1.0, 40.0, 7);
  const SeriesStats s = block_average(x);
  EXPECT_NEAR(s.mean, 40.0, 4 / std::sqrt(4096.0));  // 4 sigma of the mean
  EXPECT_NEAR(s.std, 1.0, 0.05);
  EXPECT_NEAR(s.stderr_mean, 1 / 64.0, 0.35 / 64.0);  // sigma / sqrt(n), block noise ~ 30 %
}

TEST(Statistics, CorrelatedSeriesStandardErrorGrowsAsAr1Predicts) {
  const double a = 0.9, n = 16384;
  const auto x = ar1(static_cast<std::size_t>(n), a, 1.0, 0.0, 11);
  const SeriesStats s = block_average(x);
  const double sigma_x = 1 / std::sqrt(1 - a * a);
  const double expected = sigma_x / std::sqrt(n) * std::sqrt((1 + a) / (1 - a));
  EXPECT_NEAR(s.stderr_mean, expected, 0.35 * expected);
  EXPECT_GT(s.stderr_mean, 3 * s.std / std::sqrt(n));  // the naive error is ~4.4x too small
  EXPECT_THROW(block_average(std::vector<double>{}), Error);
}

// A slumping bed's angle (the sugar drum, docs/MEASUREMENT.md): each cycle rises slowly over
// 80 % of its length and falls in the rest, its length 30-50 samples and its amplitude 5-9
// deg drawn anew, its level offset by a normal deviate of 1 deg (the bed fails at a different
// angle each time), plus noise of 0.3 deg. The series' true mean is `mean`.
std::vector<double> slumps(std::size_t n, double mean, std::uint64_t seed) {
  Random rng(seed);
  std::vector<double> x;
  while (x.size() < n) {
    const auto length = static_cast<std::size_t>(rng.uniform(30.0, 51.0));
    const double a = rng.uniform(5.0, 9.0), level = rng.normal(0, 1.0);
    const std::size_t rise = length * 4 / 5;
    for (std::size_t i = 0; i < length; ++i) {
      // linear from -a/2 to a/2 over the rise, back over the fall: mean 0 over the cycle
      const double u = i < rise ? (static_cast<double>(i) + 0.5) / static_cast<double>(rise)
                                : 1.0 - (static_cast<double>(i - rise) + 0.5) / static_cast<double>(length - rise);
      x.push_back(mean + level + a * (u - 0.5) + rng.normal(0, 0.3));
    }
  }
  x.resize(n);
  return x;
}

TEST(Statistics, CyclesAreTheSwingsNotTheNoise) {
  const auto x = slumps(400, 45.0, 3);  // about 10 cycles
  const CycleStats c = cycle_stats(x);
  EXPECT_GE(c.cycles, 8u);
  EXPECT_LE(c.cycles, 11u);
  EXPECT_NEAR(c.mean_length, 40.0, 6.0);
  const auto noise = ar1(400, 0.0, 1.0, 0.0, 9);  // white noise: a crossing every few samples
  EXPECT_GT(cycle_stats(noise).cycles, 40u);
  EXPECT_EQ(cycle_stats(std::vector<double>(50, 3.0)).cycles, 0u);  // a constant never crosses
  std::vector<double> ramp(100);
  for (std::size_t i = 0; i < ramp.size(); ++i) ramp[i] = static_cast<double>(i);
  EXPECT_EQ(cycle_stats(ramp).cycles, 0u);
}

// Coverage over many windows of the slump series: how often the true mean lies within 2
// standard errors of the window's mean. Block averaging alone on windows of 1.5 swings (60
// samples: the early stop's 0.6 s at 30 rpm) covers it less often than 95 %; the window
// statistics cover it, there by the window's std (fewer than 2 cycles: conservative) and on
// windows of 8 swings by the larger of the two errors.
TEST(Statistics, WindowErrorCoversTheMeanOfASlumpingBed) {
  auto coverage = [](std::size_t n, bool blocks_only) {
    int inside = 0;
    const int trials = 400;
    for (int k = 0; k < trials; ++k) {
      const auto all = slumps(n + 60, 45.0, 100 + static_cast<std::uint64_t>(k));
      const std::span<const double> x = std::span<const double>(all).subspan(static_cast<std::size_t>(k % 60), n);
      const SeriesStats s = blocks_only ? block_average(x) : window_stats(x);
      if (std::abs(s.mean - 45.0) <= 2.0 * s.stderr_mean) ++inside;
    }
    return static_cast<double>(inside) / trials;
  };
  // measured (seeds 100-499): 0.81, 1.00 and 0.96; a calibrated error covers 95 % (binomial
  // standard deviation 1.1 % over 400 windows)
  EXPECT_LT(coverage(60, true), 0.9);
  EXPECT_GE(coverage(60, false), 0.9);
  EXPECT_GE(coverage(320, false), 0.9);
  const auto x = slumps(320, 45.0, 1);
  EXPECT_GE(window_stats(x).cycles, 6u);
  EXPECT_GE(window_stats(x).stderr_mean, block_average(x).stderr_mean);
  EXPECT_THROW(window_stats(std::vector<double>{}), Error);
}

TEST(Statistics, MserCutsTheTransient) {
  std::vector<double> x = ar1(400, 0.3, 0.3, 42.0, 5);
  for (std::size_t i = 0; i < 60; ++i) x[i] = 42.0 * static_cast<double>(i) / 60.0;  // spin-up ramp
  const std::size_t d = mser_truncation(x);
  EXPECT_GE(d, 50u);
  EXPECT_LE(d, 70u);
}

TEST(Statistics, MonitorBecomesSteadyAndStopsAtTarget) {
  MonitorSettings cfg;
  cfg.target_stderr_deg = 0.05;
  AngleMonitor monitor(cfg);
  std::vector<double> x = ar1(2000, 0.5, 0.3, 41.0, 9);
  for (std::size_t i = 0; i < 50; ++i) x[i] = 20.0 + 21.0 * static_cast<double>(i) / 50.0;
  std::size_t stopped_at = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const MonitorStatus& st = monitor.add(0.01 * static_cast<double>(i), x[i]);
    if (i < 40) {
      EXPECT_FALSE(st.steady) << i;
    }
    if (st.should_stop) {
      stopped_at = i;
      break;
    }
  }
  ASSERT_GT(stopped_at, 0u);
  const MonitorStatus& st = monitor.status();
  EXPECT_TRUE(st.steady);
  EXPECT_LE(st.stats.stderr_mean, 0.05);
  EXPECT_NEAR(st.stats.mean, 41.0, 0.2);
  EXPECT_GE(st.steady_from_time, 0.3);  // after most of the 0.5 s ramp
  EXPECT_THROW(monitor.add(0.0, 41.0), Error);  // time going backwards
}

TEST(Statistics, RampIsNeverSteady) {
  AngleMonitor monitor;
  for (int i = 0; i < 200; ++i) {
    EXPECT_FALSE(monitor.add(0.01 * i, 10.0 + 0.1 * i).steady) << i;
  }
}

}  // namespace
}  // namespace grancal::analysis
