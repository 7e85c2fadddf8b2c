#pragma once
// The drum measurement as one object a run loop (or `grancal analyze`) feeds one snapshot
// at a time: free surface -> angle, plus the regime features of each snapshot; summary()
// picks the headline window of the angle series (headline.hpp: the steady part, never the
// start-up rise), averages the angles and features over it and classifies the regime
// ("insufficient data" when the window holds fewer than headline.min_samples samples).
#include <cstddef>
#include <vector>

#include "grancal/analysis/angle.hpp"
#include "grancal/analysis/drum_frame.hpp"
#include "grancal/analysis/free_surface.hpp"
#include "grancal/analysis/headline.hpp"
#include "grancal/analysis/regime.hpp"
#include "grancal/analysis/statistics.hpp"
#include "grancal/io/snapshot.hpp"

namespace grancal::analysis {

struct FlowSettings {
  SurfaceSettings surface;
  AngleSettings angle;
  HeadlineSettings headline;  // its avalanche_drop_deg is taken from features
  FeatureSettings features;
  RegimeThresholds thresholds;
  double rpm = 0;  // drum speed (rev/min); <= 0: unknown (no Froude number, slip or flowing share)
  double gravity = 9.81;  // |g| in m/s^2 for the Froude number
};

struct FlowSample {
  double time = 0;
  AngleMeasurement angle;
  SnapshotFeatures features;
};

struct FlowSummary {
  HeadlineAngle headline;      // the window and the statistics of the line-fit angle over it
  double upper_deg = 0, lower_deg = 0, upper_lower_mean_deg = 0;  // means over the window
  int high_side = 0;           // sign of the mean slope: +1 high at +horizontal
  std::size_t samples = 0;     // all samples added
  RegimeFeatures features;     // means over the window; series features from it too
  double first_avalanche_s = NAN;  // start of the first avalanche over all samples (the
                                   // time the bed first fails); NaN without one
  Regime regime = Regime::rolling;
};

class FlowAnalyzer {
 public:
  FlowAnalyzer(const DrumGeometry& geometry, FlowSettings settings);
  // Measures one snapshot (times must not decrease). Throws grancal::Error as
  // measure_free_surface does for a snapshot without a bed.
  const FlowSample& add(const io::Snapshot& snapshot);
  // Continues from samples measured earlier (a resumed run): as if each had been add()ed.
  void restore(const std::vector<FlowSample>& samples);
  // The headline rule on the samples so far (updated by add and restore).
  const HeadlineAngle& headline() const { return headline_; }
  bool steady() const { return !samples_.empty() && headline_.steady; }
  // The run's early stop on the samples so far (headline.hpp early_stop_due).
  bool early_stop_due(bool from_rest) const {
    return !samples_.empty() && analysis::early_stop_due(headline_, from_rest);
  }
  FlowSummary summary() const;  // throws grancal::Error before the first sample
  const std::vector<FlowSample>& samples() const { return samples_; }
  const DrumFrame& frame() const { return frame_; }

 private:
  DrumFrame frame_;
  void update_headline();
  FlowSettings settings_;
  std::vector<FlowSample> samples_;
  std::vector<double> times_, angles_;
  HeadlineAngle headline_;
};

}  // namespace grancal::analysis
