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
//  - AngleMonitor: the incremental form a run loop feeds one sample at a time, with an
//    optional early stop once steady and the standard error is below a target.
#include <cstddef>
#include <span>
#include <vector>

namespace grancal::analysis {

struct SeriesStats {
  double mean = 0, std = 0, stderr_mean = 0;  // std: sample standard deviation (n - 1)
  std::size_t samples = 0;
  std::size_t block_size = 1;  // block length (samples) that gave stderr_mean
};

// Throws grancal::Error for an empty series. One sample: std = stderr = 0.
SeriesStats block_average(std::span<const double> x, std::size_t min_blocks = 8);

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
