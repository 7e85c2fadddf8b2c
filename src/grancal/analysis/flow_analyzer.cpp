#include "grancal/analysis/flow_analyzer.hpp"

#include <cmath>
#include <fmt/format.h>

#include "grancal/core/error.hpp"

namespace grancal::analysis {

FlowAnalyzer::FlowAnalyzer(const DrumGeometry& geometry, FlowSettings settings)
    : frame_(geometry), settings_(settings) {
  settings_.headline.avalanche_drop_deg = settings_.features.avalanche_drop_deg;
  require_non_negative("target standard error (deg)", settings_.headline.target_stderr_deg);
}

void FlowAnalyzer::update_headline() {
  if (!samples_.empty()) headline_ = headline_angle(times_, angles_, settings_.headline);
}

const FlowSample& FlowAnalyzer::add(const io::Snapshot& snapshot) {
  FlowSample sample;
  sample.time = snapshot.time;
  const SurfaceProfile surface = measure_free_surface(snapshot, frame_, settings_.surface);
  sample.angle = measure_angle(surface, frame_.radius(), settings_.angle);
  sample.features = measure_snapshot_features(snapshot, frame_, sample.angle, settings_.rpm, settings_.features);
  if (!samples_.empty() && sample.time < samples_.back().time)
    throw Error(fmt::format("flow analysis: snapshot at t = {} s comes before the previous one at {} s", sample.time,
                            samples_.back().time));
  samples_.push_back(sample);
  times_.push_back(sample.time);
  angles_.push_back(sample.angle.angle_deg);
  update_headline();
  return samples_.back();
}

void FlowAnalyzer::restore(const std::vector<FlowSample>& samples) {
  for (const FlowSample& sample : samples) {
    if (!std::isfinite(sample.time) || !std::isfinite(sample.angle.angle_deg))
      throw Error("flow analysis: a restored sample has a non-finite time or angle");
    if (!samples_.empty() && sample.time < samples_.back().time)
      throw Error(fmt::format("flow analysis: restored sample at t = {} s comes before the previous one at {} s",
                              sample.time, samples_.back().time));
    samples_.push_back(sample);
    times_.push_back(sample.time);
    angles_.push_back(sample.angle.angle_deg);
  }
  update_headline();
}

namespace {

// Mean of a feature that may be NaN (unknown drum speed): NaN stays NaN.
struct Mean {
  double sum = 0;
  std::size_t n = 0;
  void add(double v) {
    sum += v;
    ++n;
  }
  double value() const { return n > 0 ? sum / static_cast<double>(n) : NAN; }
};

}  // namespace

FlowSummary FlowAnalyzer::summary() const {
  if (samples_.empty()) throw Error("flow summary: no snapshot has been analysed");
  FlowSummary out;
  out.headline = headline_;
  out.samples = samples_.size();
  const std::size_t first = headline_.from_index;
  Mean upper, lower, slope, slip, airborne, carried, flowing, speed, curvature, s_shape;
  std::vector<double> times, angles;
  std::size_t resting = 0, flow_known = 0;
  for (std::size_t k = first; k < samples_.size(); ++k) {
    const FlowSample& s = samples_[k];
    if (std::isfinite(s.features.flowing_share)) {
      ++flow_known;
      if (s.features.flowing_share < settings_.thresholds.resting_flowing_share) ++resting;
    }
    upper.add(s.angle.upper_deg);
    lower.add(s.angle.lower_deg);
    slope.add(s.angle.fit.slope);
    slip.add(s.features.wall_slip);
    airborne.add(s.features.airborne_share);
    carried.add(s.features.carried_over_top_share);
    flowing.add(s.features.flowing_share);
    speed.add(s.features.mean_speed);
    curvature.add(s.angle.curvature_normalized);
    s_shape.add(s.angle.s_shape_deg);
    times.push_back(s.time);
    angles.push_back(s.angle.angle_deg);
  }
  out.upper_deg = upper.value();
  out.lower_deg = lower.value();
  out.upper_lower_mean_deg = 0.5 * (out.upper_deg + out.lower_deg);
  out.high_side = slope.value() >= 0 ? 1 : -1;
  RegimeFeatures& f = out.features;
  f.froude = settings_.rpm > 0 ? froude_number(settings_.rpm, frame_.radius(), settings_.gravity) : NAN;
  f.snapshot.wall_slip = slip.value();
  f.snapshot.airborne_share = airborne.value();
  f.snapshot.carried_over_top_share = carried.value();
  f.snapshot.flowing_share = flowing.value();
  f.snapshot.mean_speed = speed.value();
  int sense = 0;  // the sign most of the window's samples show
  for (std::size_t k = first; k < samples_.size(); ++k) sense += samples_[k].features.rotation_sense;
  f.snapshot.rotation_sense = sense > 0 ? 1 : (sense < 0 ? -1 : 0);
  f.series = measure_series_features(times, angles, settings_.features);
  out.first_avalanche_s = headline_.first_avalanche_s;
  f.resting_share = flow_known > 0 ? static_cast<double>(resting) / static_cast<double>(flow_known) : NAN;
  f.curvature_normalized = curvature.value();
  f.s_shape_deg = s_shape.value();
  out.regime = headline_.rule == WindowRule::insufficient_data ? Regime::insufficient_data
                                                                : classify_regime(f, settings_.thresholds);
  return out;
}

}  // namespace grancal::analysis
