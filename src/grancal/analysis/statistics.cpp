#include "grancal/analysis/statistics.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>

#include "grancal/core/error.hpp"

namespace grancal::analysis {

namespace {

double mean_of(std::span<const double> x) {
  double s = 0;
  for (double v : x) s += v;
  return s / static_cast<double>(x.size());
}

double variance_of(std::span<const double> x, double mean) {
  if (x.size() < 2) return 0.0;
  double s = 0;
  for (double v : x) s += (v - mean) * (v - mean);
  return s / static_cast<double>(x.size() - 1);
}

}  // namespace

SeriesStats block_average(std::span<const double> x, std::size_t min_blocks) {
  if (x.empty()) throw Error("statistics of an empty series");
  SeriesStats st;
  st.samples = x.size();
  st.mean = mean_of(x);
  st.std = std::sqrt(variance_of(x, st.mean));
  st.stderr_mean = st.std / std::sqrt(static_cast<double>(x.size()));
  std::vector<double> blocks(x.begin(), x.end());
  for (std::size_t size = 2; blocks.size() / 2 >= std::max<std::size_t>(min_blocks, 2); size *= 2) {
    std::vector<double> merged(blocks.size() / 2);
    for (std::size_t k = 0; k < merged.size(); ++k) merged[k] = 0.5 * (blocks[2 * k] + blocks[2 * k + 1]);
    blocks = std::move(merged);
    const double m = mean_of(blocks);
    const double se = std::sqrt(variance_of(blocks, m) / static_cast<double>(blocks.size()));
    if (se > st.stderr_mean) {
      st.stderr_mean = se;
      st.block_size = size;
    }
  }
  return st;
}

CycleStats cycle_stats(std::span<const double> x, double hysteresis_std) {
  CycleStats c;
  if (x.size() < 3) return c;
  const double mean = mean_of(x), h = hysteresis_std * std::sqrt(variance_of(x, mean));
  // up-crossings: the first sample above mean + h after the series was last below mean - h
  std::vector<std::size_t> starts;
  bool low = false;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (x[i] < mean - h) {
      low = true;
    } else if (low && x[i] > mean + h) {
      starts.push_back(i);
      low = false;
    }
  }
  if (starts.size() < 2) return c;
  c.cycles = starts.size() - 1;
  std::vector<double> y(c.cycles), len(c.cycles);
  double sum_y = 0, sum_l = 0;
  for (std::size_t k = 0; k < c.cycles; ++k) {
    for (std::size_t i = starts[k]; i < starts[k + 1]; ++i) y[k] += x[i];
    len[k] = static_cast<double>(starts[k + 1] - starts[k]);
    sum_y += y[k];
    sum_l += len[k];
  }
  const double m = static_cast<double>(c.cycles);
  c.mean_length = sum_l / m;
  if (c.cycles < 2) return c;
  const double r = sum_y / sum_l;
  double ss = 0;
  for (std::size_t k = 0; k < c.cycles; ++k) ss += (y[k] - r * len[k]) * (y[k] - r * len[k]);
  c.stderr_mean = std::sqrt(ss / (m - 1.0)) / (c.mean_length * std::sqrt(m));
  return c;
}

SeriesStats window_stats(std::span<const double> x) {
  SeriesStats st = block_average(x);
  const CycleStats c = cycle_stats(x);
  st.cycles = c.cycles;
  if (c.cycles < 2) {
    st.stderr_mean = std::max(st.stderr_mean, st.std);
  } else {
    st.stderr_mean = std::max(st.stderr_mean, c.stderr_mean);
  }
  return st;
}

std::size_t mser_truncation(std::span<const double> x) {
  const std::size_t n = x.size();
  if (n < 2) return 0;
  // Suffix sums give each candidate's variance in O(1).
  double sum = 0, sum2 = 0;
  std::vector<double> suffix(n + 1, 0.0), suffix2(n + 1, 0.0);
  for (std::size_t i = n; i-- > 0;) {
    sum += x[i];
    sum2 += x[i] * x[i];
    suffix[i] = sum;
    suffix2[i] = sum2;
  }
  std::size_t best = 0;
  double best_value = INFINITY;
  for (std::size_t d = 0; d <= n / 2; ++d) {
    const double m = static_cast<double>(n - d);
    const double ss = std::max(0.0, suffix2[d] - suffix[d] * suffix[d] / m);
    const double value = ss / (m * m);
    if (value < best_value) {
      best_value = value;
      best = d;
    }
  }
  return best;
}

MonitorStatus assess_series(std::span<const double> times, std::span<const double> values, const MonitorSettings& settings) {
  if (times.size() != values.size()) throw Error("steady-state test: times and values differ in length");
  MonitorStatus st;
  if (values.empty()) return st;
  const std::size_t d = mser_truncation(values);
  const std::span<const double> tail = values.subspan(d);
  bool steady = tail.size() >= std::max<std::size_t>(settings.min_steady_samples, 4);
  if (steady) {  // drift test between the two halves of the retained part
    const std::size_t half = tail.size() / 2;
    const SeriesStats a = block_average(tail.first(half)), b = block_average(tail.subspan(half));
    const double combined = std::hypot(a.stderr_mean, b.stderr_mean);
    steady = std::abs(a.mean - b.mean) <= 3.0 * combined + 1e-12;
  }
  st.steady = steady;
  if (steady) {
    st.steady_from_index = d;
    st.steady_from_time = times[d];
    st.stats = block_average(tail);
  } else {
    st.stats = block_average(values);
  }
  st.should_stop = steady && settings.target_stderr_deg > 0 && st.stats.stderr_mean <= settings.target_stderr_deg;
  return st;
}

AngleMonitor::AngleMonitor(MonitorSettings settings) : settings_(settings) {
  require_non_negative("target standard error (deg)", settings.target_stderr_deg);
}

const MonitorStatus& AngleMonitor::add(double time, double angle_deg) {
  if (!std::isfinite(time) || !std::isfinite(angle_deg)) throw Error("angle monitor: time and angle must be finite");
  if (!times_.empty() && time < times_.back()) {
    throw Error(fmt::format("angle monitor: time {} s comes before the previous sample's {} s", time, times_.back()));
  }
  times_.push_back(time);
  angles_.push_back(angle_deg);
  status_ = assess_series(times_, angles_, settings_);
  return status_;
}

}  // namespace grancal::analysis
