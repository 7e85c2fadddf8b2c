#include "grancal/analysis/headline.hpp"

#include <algorithm>
#include <fmt/format.h>

#include "grancal/analysis/regime.hpp"
#include "grancal/core/error.hpp"

namespace grancal::analysis {

std::string_view to_string(WindowRule rule) {
  switch (rule) {
    case WindowRule::from_time: return "from_time";
    case WindowRule::steady: return "steady";
    case WindowRule::first_avalanche_plus_settle: return "first_avalanche_plus_settle";
    case WindowRule::after_rise: return "after_rise";
    case WindowRule::insufficient_data: return "insufficient_data";
  }
  return "?";
}

namespace {

std::size_t index_at(std::span<const double> times, double t) {
  return static_cast<std::size_t>(std::lower_bound(times.begin(), times.end(), t - 1e-9) - times.begin());
}

// The plateau the rise climbs to: mean - 2 std of the last quarter of the series.
double plateau_level(std::span<const double> x) {
  const std::size_t n = x.size(), q = std::max<std::size_t>(1, n / 4);
  double sum = 0, sum2 = 0;
  for (std::size_t k = n - q; k < n; ++k) {
    sum += x[k];
    sum2 += x[k] * x[k];
  }
  const double mean = sum / static_cast<double>(q);
  const double var = q > 1 ? std::max(0.0, (sum2 - static_cast<double>(q) * mean * mean) / static_cast<double>(q - 1)) : 0.0;
  return mean - 2.0 * std::sqrt(var);
}

}  // namespace

HeadlineAngle headline_angle(std::span<const double> t, std::span<const double> x, const HeadlineSettings& cfg) {
  if (t.size() != x.size()) throw Error("headline angle: times and angles differ in length");
  if (x.empty()) throw Error("headline angle: the angle series is empty");
  const std::size_t n = x.size();
  HeadlineAngle h;
  // The first avalanche is the first that starts from the plateau level or above: the bed
  // fails at the top of its rise (a fall early in the rise is the settled bed adjusting).
  const double level = plateau_level(x);
  std::size_t rise_end = n;
  for (const Avalanche& a : find_avalanches(x, cfg.avalanche_drop_deg)) {
    if (x[a.start] >= level) {
      rise_end = a.start;
      break;
    }
  }
  const bool avalanche = rise_end < n;
  if (avalanche) {
    h.first_avalanche_s = t[rise_end];
    h.first_avalanche_deg = x[rise_end];
  } else {  // the first sample that reaches the plateau
    rise_end = 0;
    while (rise_end + 1 < n && x[rise_end] < level) ++rise_end;
  }
  h.rise_end_s = t[rise_end];
  h.to_index = n;
  MonitorSettings monitor;
  monitor.min_steady_samples = cfg.min_steady_samples;

  if (std::isfinite(cfg.from_s)) {
    h.rule = WindowRule::from_time;
    h.from_index = index_at(t, cfg.from_s);
    if (h.from_index < n) {
      h.steady = assess_series(t.subspan(h.from_index), x.subspan(h.from_index), monitor).steady;
      h.note = fmt::format("every sample from the given time {:.4g} s on{}", cfg.from_s,
                           h.steady ? " (it tests steady)" : " (it does not test steady)");
    }
  } else {
    const MonitorStatus after_rise = assess_series(t.subspan(rise_end), x.subspan(rise_end), monitor);
    if (after_rise.steady) {
      h.rule = WindowRule::steady;
      h.steady = true;
      h.from_index = rise_end + after_rise.steady_from_index;
      h.note = fmt::format("steady from {:.4g} s ({} after the rise)", t[h.from_index],
                           avalanche ? "MSER truncation of the series from the first avalanche"
                                     : "MSER truncation of the series");
    } else if (avalanche) {
      h.rule = WindowRule::first_avalanche_plus_settle;
      h.from_index = index_at(t, h.first_avalanche_s + cfg.settle_window_s);
      h.note = fmt::format("not steady (drift, or fewer than {} samples after the transient): from the first avalanche "
                           "at {:.4g} s + {:.3g} s",
                           cfg.min_steady_samples, h.first_avalanche_s, cfg.settle_window_s);
    } else {
      h.rule = WindowRule::after_rise;
      h.from_index = rise_end;
      h.note = fmt::format("not steady and no avalanche: from the end of the rise at {:.4g} s", h.rise_end_s);
    }
  }
  const std::size_t in_window = h.from_index < n ? n - h.from_index : 0;
  if (in_window < cfg.min_samples) {
    const std::string why = fmt::format("insufficient data: {} sample(s) in the window ({}), at least {} needed", in_window,
                                        h.note.empty() ? std::string(to_string(h.rule)) : h.note, cfg.min_samples);
    h.rule = WindowRule::insufficient_data;
    h.steady = false;
    h.note = why;
    if (in_window == 0) h.from_index = 0;
  }
  h.from_s = t[h.from_index];
  h.to_s = t[n - 1];
  h.stats = window_stats(x.subspan(h.from_index));
  // the window spans enough of the angle's swing, or the angle does not swing (headline.hpp)
  const bool swing_covered = h.stats.cycles >= cfg.min_cycles || h.stats.std <= cfg.still_std_deg;
  h.converged = h.steady && cfg.target_stderr_deg > 0 && swing_covered && h.stats.stderr_mean <= cfg.target_stderr_deg;
  return h;
}

}  // namespace grancal::analysis
