#pragma once
// The headline angle of a run (docs/MEASUREMENT.md): the line-fit angle of each snapshot
// (angle.hpp's angle_deg) averaged over the steady part of the series, never over the
// start-up rise from the flat bed. A pure function of the series, so that the run control,
// `grancal analyze` and scripts all call one rule.
//
// The rise ends at the start of the first avalanche: the first fall of the angle by at
// least avalanche_drop_deg (regime.hpp's find_avalanches) that starts at or above the
// plateau level, the mean minus 2 standard deviations of the last quarter of the series (a
// fall early in the rise is the bed adjusting, not failing). Without one, the rise ends at
// the first sample that reaches the plateau level. The window, first rule that applies:
//  - from_time: from_s is given (analyze --from-time): every sample from from_s on;
//  - steady: the series from the end of the rise tests steady (assess_series: MSER
//    truncation, then no drift between the two halves of what remains): what remains;
//  - first_avalanche_plus_settle: not steady, with an avalanche: from its start plus
//    settle_window_s (the window of liggghts-drum and validation/);
//  - after_rise: not steady, no avalanche: from the end of the rise.
// With fewer than min_samples samples in the window the rule is insufficient_data (the
// statistics are still those of the window, or of every sample when it is empty).
// The standard error is window_stats' (statistics.hpp: the larger of block averaging's and
// the regenerative cycles'); converged means steady, at least min_cycles complete cycles of
// the angle's swing in the window, and a standard error at most target_stderr_deg (> 0).
// Without the cycles a window shorter than one slump of the bed can test steady with a small
// block-average error: the sugar drum at 30 rpm stopped on 0.6 s at 48.41 +- 0.38 deg where
// its angle swings by 3-9 deg every 0.3-0.6 s (docs/MEASUREMENT.md). A window whose angle does
// not swing at all (std at most still_std_deg) needs no cycles: a bed that slides on the wall
// as one block holds its angle to 1e-6 deg, so its cycles count round-off's crossings of the
// mean, which gave the sugar drum's slipping set 0 cycles at 10 rpm (no stop in 2 s) and 4 at
// 20 rpm (docs/MEASUREMENT.md).
#include <cmath>
#include <cstddef>
#include <span>
#include <string>
#include <string_view>

#include "grancal/analysis/statistics.hpp"

namespace grancal::analysis {

enum class WindowRule { from_time, steady, first_avalanche_plus_settle, after_rise, insufficient_data };
std::string_view to_string(WindowRule rule);

struct HeadlineSettings {
  std::size_t min_samples = 10;          // fewer in the window: insufficient data
  std::size_t min_steady_samples = 20;   // assess_series' minimum after the truncation
  double settle_window_s = 0.1;          // after the first avalanche's start
  double avalanche_drop_deg = 2.5;       // FeatureSettings::avalanche_drop_deg
  double target_stderr_deg = 0.0;        // > 0: `converged` once steady and stderr <= target
  std::size_t min_cycles = 4;            // ... and at least this many complete cycles in the window,
  double still_std_deg = 0.01;           // unless the angle's std there is at most this (no swing)
  double from_s = NAN;                   // finite: the window starts here (from_time rule)
};

struct HeadlineAngle {
  WindowRule rule = WindowRule::insufficient_data;
  SeriesStats stats;               // mean, std, stderr of the line-fit angle over the window (deg)
  std::size_t from_index = 0, to_index = 0;  // window = samples [from_index, to_index)
  double from_s = NAN, to_s = NAN;           // times of its first and last samples
  double rise_end_s = NAN;                   // where the start-up rise ends
  double first_avalanche_s = NAN;            // start of that first avalanche; NaN without one
  double first_avalanche_deg = NAN;          // the line-fit angle at that time (the peak the bed first fails at)
  bool steady = false;             // the window is a tested steady state
  bool converged = false;          // steady, stats.cycles >= min_cycles (or std <= still_std_deg),
                                   // stats.stderr_mean <= target (> 0)
  std::string note;                // one line: why this window (and why not steady)
};

// times ascending, one angle (deg) per time. Throws grancal::Error for an empty series or
// mismatched lengths.
HeadlineAngle headline_angle(std::span<const double> times, std::span<const double> angles_deg,
                             const HeadlineSettings& settings = {});

// The run's early stop (drum/run.cpp): the headline converged and, for a drum turning from
// rest, the rise has ended with the bed's first avalanche (the steady window then starts
// after its fall: MSER truncation). Before the bed has ever failed a short window near the
// top of the rise can test steady (the sugar drum at 10 rpm rises to 51 deg in 0.9 s, where
// 21 samples test steady, and fails after that). A bed that is flowing already (a speed
// ladder's later stage) needs no avalanche.
inline bool early_stop_due(const HeadlineAngle& h, bool from_rest) {
  return h.converged && (!from_rest || std::isfinite(h.first_avalanche_s));
}

}  // namespace grancal::analysis
