#include "grancal/campaign/point_source.hpp"

#include <gtest/gtest.h>

#include "grancal/campaign/store.hpp"
#include "test_util.hpp"

namespace grancal::campaign {
namespace {

using test::ScratchDir;
using test::synthetic_campaign;

// Thesis Table 4 (section 4.5.2): rolling slowest, static fastest, runs 1..25.
TEST(FixedDesign, FullFactorialReproducesThesisTable4Numbering) {
  ScratchDir dir("design-table4");
  const std::vector<ParameterSet> sets = fixed_design(load_campaign(dir.write("c.toml", synthetic_campaign())));
  ASSERT_EQ(sets.size(), 25u);
  const double levels[] = {0, 0.25, 0.5, 0.75, 1.0};
  for (int run = 1; run <= 25; ++run) {
    const ParameterSet& s = sets[static_cast<std::size_t>(run - 1)];
    EXPECT_EQ(s.point, run);
    EXPECT_DOUBLE_EQ(s.values[0], levels[(run - 1) / 5]) << "rolling of run " << run;
    EXPECT_DOUBLE_EQ(s.values[1], levels[(run - 1) % 5]) << "static of run " << run;
  }
  // The thesis's Table 7 best fits: run 23 = (1.0, 0.5), run 24 = (1.0, 0.75).
  EXPECT_EQ(sets[22].values, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(sets[23].values, (std::vector<double>{1.0, 0.75}));
}

TEST(FixedDesign, LatinHypercubeHasTheRequestedPointsInsideTheBounds) {
  ScratchDir dir("design-lhs");
  std::string text = synthetic_campaign("\n[design]\nkind = \"latin_hypercube\"\npoints = 7\nseed = 4\n");
  const std::vector<ParameterSet> sets = fixed_design(load_campaign(dir.write("c.toml", text)));
  ASSERT_EQ(sets.size(), 7u);
  for (const ParameterSet& s : sets)
    for (double v : s.values) {
      EXPECT_GE(v, 0.0);
      EXPECT_LE(v, 1.0);
    }
}

// Objective of point_source.hpp: sum_c w_c ((angle_c - measured_c) / u_c)^2.
TEST(WeightedObjective, IsTheWeightedSumOfSquaredNormalisedErrors) {
  ScratchDir dir("objective");
  std::string text = synthetic_campaign();
  text.replace(text.rfind("uncertainty_deg = 0.5"), 21, "uncertainty_deg = 0.25\nweight = 2.0");
  const CampaignSpec spec = load_campaign(dir.write("c.toml", text));
  RunRecord a, b;
  a.status = b.status = "ok";
  a.rpm = 10;
  a.angle.mean = 34.0;  // measured 33.0, u 0.5: z = 2
  b.rpm = 20;
  b.angle.mean = 33.5;  // measured 34.0, u 0.25, w 2: 2 * (-2)^2 = 8
  EXPECT_NEAR(*weighted_objective(spec, {a, b}), 4.0 + 8.0, 1e-12);
  b.status = "failed";
  EXPECT_FALSE(weighted_objective(spec, {a, b}).has_value());
}

// With screening, the sets screened out past the measured angle at the screening speed (on the
// side asked) that have no run at the speed asked: they say nothing there.
TEST(ScreenedOutPast, NamesTheSetsScreenedOutOnThatSideThatDidNotRunThatSpeed) {
  CampaignSpec spec;
  spec.conditions = {Condition{}, Condition{}};
  spec.conditions[0].rpm = 10;
  spec.conditions[0].angle_deg = 49.0;
  spec.conditions[1].rpm = 30;
  spec.conditions[1].angle_deg = 40.0;
  spec.design.screen_deg = 3.0;
  spec.design.screen_rpm = 30.0;
  auto run = [](int point, double rpm, double angle) {
    RunRecord r;
    r.point = point;
    r.rpm = rpm;
    r.status = "ok";
    r.angle.mean = angle;
    return r;
  };
  const std::vector<RunRecord> runs = {
      run(1, 30, 45.0),                     // 5 deg above at 30 rpm: screened out, no 10 rpm run
      run(2, 30, 41.0), run(2, 10, 40.0),   // passed
      run(3, 30, 35.0),                     // 5 deg below: screened out
      run(4, 30, 43.5), run(4, 10, 42.0),   // 3.5 deg above but ran 10 rpm (an older campaign without screening)
      run(5, 30, 43.0)};                    // exactly 3 deg above: within the screen
  EXPECT_EQ(screened_out_past(spec, runs, 10, true), (std::vector<int>{1}));
  EXPECT_EQ(screened_out_past(spec, runs, 10, false), (std::vector<int>{3}));
  EXPECT_TRUE(screened_out_past(spec, runs, 30, true).empty()) << "the screening speed itself";
  std::vector<RunRecord> failed = runs;
  failed[0].status = "failed";
  EXPECT_TRUE(screened_out_past(spec, failed, 10, true).empty());
  spec.design.screen_deg = 0.0;
  EXPECT_TRUE(screened_out_past(spec, runs, 10, true).empty()) << "no screening";
}

}  // namespace
}  // namespace grancal::campaign
