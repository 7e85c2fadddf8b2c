#pragma once
// Flow regime of a rotating drum (Henein 1983): slipping, slumping, rolling, cascading,
// cataracting, centrifuging, classified from measured features, each reported so that a
// reader can check the call.
//
// Snapshot features (measure_snapshot_features), with d the mean diameter, the fitted
// surface line from angle.hpp and "near the wall" meaning within wall_band_diameters * d of
// the drum's cylinder:
//  - wall_slip = 1 - |<v_t / (w r)>| over bed particles near the wall (v_t the tangential
//    in-plane velocity, r the distance from the axis): 0 when the bed follows the wall,
//    1 when it stands still. NaN without a drum speed.
//  - airborne_share: share of particles more than gap_diameters * d above the surface
//    line and not near the wall.
//  - carried_over_top_share: share of particles near the wall, above the drum centre and
//    more than gap_diameters * d above the surface line.
//  - flowing_share: share of bed particles whose velocity differs from solid-body rotation
//    w x (p - c) by more than flowing_speed_fraction * w R. NaN without a drum speed.
//  - mean_speed: mean |v| of the particles inside the drum (m/s).
// Series features (measure_series_features): avalanches are runs of falling angle whose
// total fall exceeds avalanche_drop_deg; the first one starts at first_avalanche_s.
// resting_share (FlowAnalyzer): share of the snapshots in which the bed rests, i.e. its
// flowing_share is below RegimeThresholds::resting_flowing_share. Slumping is the bed
// alternately at rest and avalanching (Mellmann 2001), so avalanches of a bed that never
// rests are fluctuations of a continuous flow, not slumps.
#include <cmath>
#include <cstddef>
#include <span>
#include <string_view>
#include <vector>

#include "grancal/analysis/angle.hpp"
#include "grancal/analysis/drum_frame.hpp"
#include "grancal/io/snapshot.hpp"

namespace grancal::analysis {

// insufficient_data: too few samples to name one (FlowAnalyzer's headline window holds fewer
// than HeadlineSettings::min_samples); classify_regime never returns it.
enum class Regime { slipping, slumping, rolling, cascading, cataracting, centrifuging, insufficient_data };
std::string_view to_string(Regime regime);

// Fr = w^2 R / g with w = 2 pi n / 60 (PHYSICS.md, "Drum quantities").
double froude_number(double rpm, double drum_radius, double g);

struct FeatureSettings {
  double wall_band_diameters = 1.5;
  double gap_diameters = 2.0;
  double flowing_speed_fraction = 0.2;
  double avalanche_drop_deg = 2.5;
};

struct SnapshotFeatures {
  double wall_slip = 0;
  double airborne_share = 0;
  double carried_over_top_share = 0;
  double flowing_share = 0;
  double mean_speed = 0;  // m/s
  int rotation_sense = 0;  // +1 / -1: bed near the wall turns positively / negatively about the axis; 0 unknown
};

// rpm <= 0 or NaN: unknown drum speed (wall_slip and flowing_share are NaN).
SnapshotFeatures measure_snapshot_features(const io::Snapshot& snapshot, const DrumFrame& frame,
                                           const AngleMeasurement& angle, double rpm, const FeatureSettings& settings = {});

struct SeriesFeatures {
  std::size_t avalanches = 0;
  double avalanche_mean_drop_deg = 0;  // mean fall per avalanche
  double avalanche_period_s = 0;       // mean time between avalanche starts (0 with < 2)
  double angle_range_deg = 0;          // max - min of the series
  double first_avalanche_s = NAN;      // start of the first avalanche; NaN without one
};
SeriesFeatures measure_series_features(std::span<const double> times, std::span<const double> angles_deg,
                                       const FeatureSettings& settings = {});

// The avalanches of an angle series: runs of falling samples [start, end] whose total fall
// x[start] - x[end] is at least drop_deg, in order.
struct Avalanche {
  std::size_t start = 0, end = 0;
};
std::vector<Avalanche> find_avalanches(std::span<const double> angles_deg, double drop_deg);

struct RegimeFeatures {
  double froude = 0;  // NaN when the drum speed is unknown
  SnapshotFeatures snapshot;
  SeriesFeatures series;
  double resting_share = NAN;       // share of resting snapshots; NaN when the drum speed is unknown
  double curvature_normalized = 0;  // kappa R (angle.hpp)
  double s_shape_deg = 0;           // angle.hpp
};

struct RegimeThresholds {
  double centrifuging_froude = 1.0;         // w >= w_c = sqrt(g / R), thesis equation 31
  double centrifuging_carried_share = 0.3;
  double cataracting_airborne_share = 0.02;
  double cataracting_carried_share = 0.03;
  double slipping_wall_slip = 0.5;
  std::size_t slumping_avalanches = 2;
  double resting_flowing_share = 0.02;  // below: no flowing layer (the stick phase of slumping)
  double slumping_resting_share = 0.1;  // avalanches make slumping only if the bed rests this often
  double cascading_s_shape_deg = 3.0;
  double cascading_curvature = 0.3;  // |kappa R|
};

// First match in this order: centrifuging, cataracting, slipping, slumping (avalanches of a
// bed that rests between them, or a bed turning with the wall without a flowing layer),
// cascading (S-shape or curvature), rolling. NaN features skip their rule; with an unknown
// resting_share, avalanches alone make slumping.
Regime classify_regime(const RegimeFeatures& features, const RegimeThresholds& thresholds = {});

}  // namespace grancal::analysis
