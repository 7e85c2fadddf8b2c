#pragma once
// Statistics of a measured time series (the angle at every output interval):
//  - block averaging (Flyvbjerg & Petersen 1989): the series is halved into blocks of
//    2^k samples; the standard error of the mean at level k is sqrt(var(block means) / nb);
//    correlated samples make it grow with k until blocks are longer than the correlation
//    time. We report the largest value over the levels that keep >= min_blocks blocks
//    (a conservative plateau estimate).
//  - steady state: MSER (White 1997) picks the truncation d minimising
//    sum_{i>=d} (x_i - mean_d)^2 / (n - d)^2 over d <= n/2; the flow counts as steady once
//    at least min_steady_samples remain after d and the means of the two halves of the
//    remainder agree within 3 combined standard errors (no drift).
//  - regenerative cycles (Crane & Iglehart 1975; the ratio estimator of Law & Kelton,
//    "Simulation Modeling and Analysis", section 9.5.3): a slumping bed's angle swings
//    through cycles much longer than a block of a short window (the sugar drum: 3-9 deg
//    every 0.3-0.6 s), which block averaging cannot see. The series is cut at each upward
//    crossing of its mean (from below mean - h to above mean + h, h = half its standard
//    deviation, so that noise about the mean is not a crossing); over the m complete cycles,
//    Y_k the sum and L_k the number of samples of cycle k, r = sum Y / sum L and
//    s.e. = sqrt(sum (Y_k - r L_k)^2 / (m - 1)) / (mean L sqrt(m)).
//    window_stats reports the larger of the two standard errors; below 2 complete cycles the
//    window holds at most one swing and its mean is known no better than its standard
//    deviation, which it then reports.
//  - AngleMonitor: the incremental form a run loop feeds one sample at a time, with an
//    optional early stop once steady and the standard error is below a target.
#include <cmath>
#include <cstddef>
#include <span>
#include <vector>

namespace grancal::analysis {

struct SeriesStats {
  double mean = 0, std = 0, stderr_mean = 0;  // std: sample standard deviation (n - 1)
  std::size_t samples = 0;
  std::size_t block_size = 1;  // block length (samples) that gave the block-average error
  std::size_t cycles = 0;      // window_stats: complete regenerative cycles in the series
};

// Throws grancal::Error for an empty series. One sample: std = stderr = 0.
SeriesStats block_average(std::span<const double> x, std::size_t min_blocks = 8);

struct CycleStats {
  std::size_t cycles = 0;    // complete cycles (upward crossing to upward crossing)
  double stderr_mean = NAN;  // ratio estimator's standard error; NaN below 2 cycles
  double mean_length = 0;    // samples per complete cycle; 0 without one
};

// The regenerative cycles of a series (see the top of this file).
CycleStats cycle_stats(std::span<const double> x, double hysteresis_std = 0.5);

// Mean, std and the larger of the block-average and cycle standard errors (top of this
// file): the statistics of a headline window. Throws grancal::Error for an empty series.
SeriesStats window_stats(std::span<const double> x);

// MSER truncation index d in [0, n/2].
std::size_t mser_truncation(std::span<const double> x);

struct MonitorSettings {
  std::size_t min_steady_samples = 20;
  double target_stderr_deg = 0.0;  // > 0 enables should_stop
};

struct MonitorStatus {
  bool steady = false;
  std::size_t steady_from_index = 0;  // valid when steady
  double steady_from_time = 0;        // s, valid when steady
  SeriesStats stats;                  // of the steady part, or of all samples before steady
  bool should_stop = false;           // steady and stats.stderr_mean <= target (target > 0)
};

// Steady-state test on a whole series (times ascending).
MonitorStatus assess_series(std::span<const double> times, std::span<const double> values, const MonitorSettings& settings);

class AngleMonitor {
 public:
  explicit AngleMonitor(MonitorSettings settings = {});
  // Adds one sample (time must not decrease) and returns the updated status.
  const MonitorStatus& add(double time, double angle_deg);
  const MonitorStatus& status() const { return status_; }
  const std::vector<double>& times() const { return times_; }
  const std::vector<double>& angles() const { return angles_; }

 private:
  MonitorSettings settings_;
  std::vector<double> times_, angles_;
  MonitorStatus status_;
};

}  // namespace grancal::analysis
