#include "grancal/analysis/regime.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "grancal/analysis/flow_analyzer.hpp"
#include "grancal/core/random.hpp"
#include "synthetic_bed.hpp"

namespace grancal::analysis {
namespace {

using testing::BedSpec;

// The bed of a 40-deg surface turning as a solid body at rpm about +y: v = w x p.
io::Snapshot solid_body_bed(double angle_deg, double rpm, double time) {
  BedSpec spec;
  spec.surface = testing::inclined_surface(angle_deg, spec.drum_radius);
  io::Snapshot s = testing::make_bed(spec);
  const Vec3 w{0, 2 * pi * rpm / 60, 0};
  for (std::size_t i = 0; i < s.size(); ++i) s.velocity[i] = cross(w, s.position[i]);
  s.time = time;
  return s;
}

// An angle series sampled every 0.01 s that rises linearly from low_deg by rise_deg over
// period - 1 samples and falls back at once: 200 samples.
struct AngleSeries {
  std::vector<double> t, x;
};
AngleSeries sawtooth(double low_deg, double rise_deg, int period) {
  AngleSeries s;
  for (int i = 0; i < 200; ++i) {
    s.t.push_back(0.01 * i);
    s.x.push_back(low_deg + rise_deg * (i % period) / (period - 1));
  }
  return s;
}

TEST(Regime, FroudeNumber) {
  // Fr = w^2 R / g with w = 2 pi n / 60: sugar drum at 10 rpm, R = 24 mm -> 2.68e-3 (DATA.md)
  EXPECT_NEAR(froude_number(10, 0.024, 9.81), 2.68e-3, 0.01e-3);
  // glass drum at 20 rpm, R = 0.1205 m -> 0.0539 (DATA.md Table 2)
  EXPECT_NEAR(froude_number(20, 0.1205, 9.81), 0.0539, 0.0002);
}

// Solid-body rotation: no slip, no flowing layer, a flat surface whose angle rises with
// the drum. It must not be called cascading (nor rolling): it is the stick phase.
TEST(Regime, SolidBodyRotationIsNotCascading) {
  FlowSettings cfg;
  cfg.rpm = 5;
  BedSpec spec;
  FlowAnalyzer analyzer(testing::geometry_of(spec), cfg);
  // 12 snapshots at one angle: enough for a regime (headline min_samples = 10), too few to test steady
  for (int k = 0; k < 12; ++k) analyzer.add(solid_body_bed(32, cfg.rpm, 0.033 * k));
  const FlowSummary s = analyzer.summary();
  EXPECT_NEAR(s.features.snapshot.wall_slip, 0.0, 0.05);
  EXPECT_LT(s.features.snapshot.flowing_share, 0.01);
  EXPECT_DOUBLE_EQ(s.features.resting_share, 1.0);  // at rest in the drum's frame in every snapshot
  EXPECT_NE(s.regime, Regime::cascading);
  EXPECT_EQ(s.regime, Regime::slumping);
  EXPECT_FALSE(s.headline.steady);  // 12 samples: fewer than the steady test's 20
  EXPECT_EQ(s.headline.rule, WindowRule::after_rise);
  EXPECT_TRUE(std::isnan(s.first_avalanche_s));

  // mean speed of a solid body: mean of w r over the particles inside the drum
  const io::Snapshot last = solid_body_bed(35, cfg.rpm, 0.2);
  const double w = 2 * pi * cfg.rpm / 60;
  double expected = 0;
  std::size_t inside = 0;
  for (const Vec3& p : last.position) {
    const double r = std::hypot(p.x, p.z);
    if (r > spec.drum_radius) continue;
    expected += w * r;
    ++inside;
  }
  expected /= static_cast<double>(inside);
  EXPECT_GT(inside, 100u);
  FlowAnalyzer one(testing::geometry_of(spec), cfg);
  EXPECT_NEAR(one.add(last).features.mean_speed, expected, 1e-12 * expected);
}

// Three snapshots cannot name a regime: the summary says so instead of guessing one.
TEST(Regime, TooFewSnapshotsAreInsufficientData) {
  FlowSettings cfg;
  cfg.rpm = 5;
  BedSpec spec;
  FlowAnalyzer analyzer(testing::geometry_of(spec), cfg);
  for (int k = 0; k < 3; ++k) analyzer.add(solid_body_bed(32, cfg.rpm, 0.1 * k));
  const FlowSummary s = analyzer.summary();
  EXPECT_EQ(s.regime, Regime::insufficient_data);
  EXPECT_EQ(to_string(s.regime), "insufficient data");
  EXPECT_EQ(s.headline.rule, WindowRule::insufficient_data);
  EXPECT_FALSE(analyzer.steady());
}

TEST(Regime, SlumpingAngleSeriesIsSlumping) {
  // Sawtooth: the bed rises with the wall from 32 to 40 deg, then avalanches back.
  const AngleSeries series = sawtooth(32.0, 8.0, 25);
  RegimeFeatures f;
  f.froude = froude_number(1, 0.024, 9.81);
  f.snapshot.flowing_share = 0.3;  // mid-avalanche snapshots show flow
  f.series = measure_series_features(series.t, series.x);
  EXPECT_EQ(f.series.avalanches, 7u);  // drops at i = 25, 50, ..., 175
  EXPECT_NEAR(f.series.avalanche_mean_drop_deg, 8.0, 1e-9);
  EXPECT_NEAR(f.series.avalanche_period_s, 0.25, 1e-9);
  EXPECT_NEAR(f.series.first_avalanche_s, 0.24, 1e-12);  // the fall from i = 24 to 25
  EXPECT_EQ(classify_regime(f), Regime::slumping);  // resting share unknown: avalanches decide
  f.resting_share = 0.6;                            // at rest between the avalanches
  EXPECT_EQ(classify_regime(f), Regime::slumping);
}

TEST(Regime, AvalanchesOfABedThatNeverRestsAreNotSlumping) {
  // The same sawtooth of the angle, but the bed flows in every snapshot: the falls are
  // fluctuations of a continuous flow (a short surface of large beads), so the surface
  // shape decides between rolling and cascading.
  const AngleSeries series = sawtooth(32.0, 4.0, 50);
  RegimeFeatures f;
  f.froude = froude_number(20, 0.1205, 9.81);
  f.snapshot.flowing_share = 0.9;
  f.series = measure_series_features(series.t, series.x);
  ASSERT_EQ(f.series.avalanches, 3u);
  f.resting_share = 0.0;
  EXPECT_EQ(classify_regime(f), Regime::rolling);
  f.s_shape_deg = 4.0;
  EXPECT_EQ(classify_regime(f), Regime::cascading);
  // resting in fewer snapshots than slumping_resting_share: still a continuous flow
  f.resting_share = 0.5 * RegimeThresholds{}.slumping_resting_share;
  EXPECT_EQ(classify_regime(f), Regime::cascading);
  f.resting_share = RegimeThresholds{}.slumping_resting_share;
  EXPECT_EQ(classify_regime(f), Regime::slumping);
}

TEST(Regime, NoisyRollingSeriesHasNoAvalanches) {
  Random rng(4);
  std::vector<double> t, x;
  for (int i = 0; i < 500; ++i) {
    t.push_back(0.01 * i);
    x.push_back(41.0 + rng.normal(0, 0.4));
  }
  RegimeFeatures f;
  f.snapshot.flowing_share = 0.2;
  f.series = measure_series_features(t, x);
  EXPECT_EQ(f.series.avalanches, 0u);
  EXPECT_TRUE(std::isnan(f.series.first_avalanche_s));
  EXPECT_EQ(classify_regime(f), Regime::rolling);
  f.s_shape_deg = 6;
  EXPECT_EQ(classify_regime(f), Regime::cascading);
}

TEST(Regime, RuleOrderForTheOtherRegimes) {
  RegimeFeatures f;
  f.snapshot.flowing_share = 0.2;
  f.froude = 1.2;
  EXPECT_EQ(classify_regime(f), Regime::centrifuging);
  f.froude = 0.5;
  f.snapshot.airborne_share = 0.05;
  EXPECT_EQ(classify_regime(f), Regime::cataracting);
  f.snapshot.airborne_share = 0.0;
  f.snapshot.wall_slip = 0.9;
  EXPECT_EQ(classify_regime(f), Regime::slipping);
  EXPECT_EQ(to_string(Regime::cataracting), "cataracting");
}

// A bed at rest in a turning drum: full slip; 30 airborne particles of ~10,000 (0.3 %).
TEST(Regime, SnapshotFeaturesOfASlippingBed) {
  BedSpec spec;
  spec.surface = testing::inclined_surface(20, spec.drum_radius);
  spec.airborne = 30;
  const io::Snapshot bed = testing::make_bed(spec);
  const DrumFrame frame(testing::geometry_of(spec));
  const AngleMeasurement a = measure_angle(measure_free_surface(bed, frame), frame.radius());
  const SnapshotFeatures f = measure_snapshot_features(bed, frame, a, 10);
  EXPECT_NEAR(f.wall_slip, 1.0, 1e-9);
  EXPECT_NEAR(f.airborne_share, 30.0 / static_cast<double>(bed.size()), 10.0 / static_cast<double>(bed.size()));
  EXPECT_LT(f.carried_over_top_share, 0.005);
  const SnapshotFeatures unknown = measure_snapshot_features(bed, frame, a, 0);
  EXPECT_TRUE(std::isnan(unknown.wall_slip));
}

}  // namespace
}  // namespace grancal::analysis
