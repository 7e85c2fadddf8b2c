#include "grancal/analysis/statistics.hpp"

#include <cmath>
#include <gtest/gtest.h>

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
