#pragma once
// The drum measurement as one object a run loop (or `grancal analyze`) feeds one snapshot
// at a time: free surface -> angle -> AngleMonitor, plus the regime features of each
// snapshot; summary() averages them over the steady part of the run (all samples while
// the flow is not yet steady) and classifies the regime.
#include <cstddef>
#include <vector>

#include "grancal/analysis/angle.hpp"
#include "grancal/analysis/drum_frame.hpp"
#include "grancal/analysis/free_surface.hpp"
#include "grancal/analysis/regime.hpp"
#include "grancal/analysis/statistics.hpp"
#include "grancal/io/snapshot.hpp"

namespace grancal::analysis {

struct FlowSettings {
  SurfaceSettings surface;
  AngleSettings angle;
  MonitorSettings monitor;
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
  MonitorStatus status;        // angle statistics (of angle_deg) and steady state
  double upper_deg = 0, lower_deg = 0, dynamic_deg = 0;  // means over the summarised samples
  int high_side = 0;           // sign of the mean slope: +1 high at +horizontal
  std::size_t samples = 0;     // all samples added
  std::size_t summarised = 0;  // samples averaged (the steady ones when steady)
  RegimeFeatures features;     // means over the summarised samples; series from them too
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
  bool steady() const { return monitor_.status().steady; }
  bool should_stop() const { return monitor_.status().should_stop; }
  FlowSummary summary() const;  // throws grancal::Error before the first sample
  const std::vector<FlowSample>& samples() const { return samples_; }
  const DrumFrame& frame() const { return frame_; }

 private:
  DrumFrame frame_;
  FlowSettings settings_;
  AngleMonitor monitor_;
  std::vector<FlowSample> samples_;
};

}  // namespace grancal::analysis
