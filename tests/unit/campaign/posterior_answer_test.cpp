#include "grancal/campaign/posterior_answer.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "test_util.hpp"

namespace grancal::campaign {
namespace {

using test::ScratchDir;

// A drum campaign over (rolling, static) whose first condition also measured the surface's
// curvature (kappa R) and the first-avalanche angle.
CampaignSpec drum_campaign_with_curvature(const ScratchDir& dir) {
  const std::string text = test::drum_campaign(
      "curvature = -0.025\ncurvature_uncertainty = 0.005\nfirst_avalanche_angle_deg = 38.0\n"
      "first_avalanche_uncertainty_deg = 1.0",
      "\n[design]\nkind = \"sequential\"\nbudget = 30\n");
  return load_campaign(dir.write("drum.toml", text));
}

// Runs over a 5 x 5 grid at both speeds, angle = 20 + 15 static + 5 rolling + 0.1 rpm (the
// synthetic campaign's), curvature -0.1 rolling and first avalanche angle + 5 when `observed`.
std::vector<RunRecord> grid_runs(bool observed) {
  std::vector<RunRecord> runs;
  int run = 0;
  for (double rolling : {0.0, 0.25, 0.5, 0.75, 1.0})
    for (double stat : {0.0, 0.25, 0.5, 0.75, 1.0})
      for (double rpm : {10.0, 20.0}) {
        RunRecord r;
        r.run = ++run;
        r.point = (run + 1) / 2;
        r.rpm = rpm;
        r.params = {rolling, stat};
        r.status = "ok";
        const double a = 20 + 15 * stat + 5 * rolling + 0.1 * rpm;
        r.angle = {a, 0.5, 0.1, a + 2, a - 2, 40};
        r.regime = "rolling";
        if (observed) r.curvature = -0.1 * rolling, r.first_avalanche_deg = a + 5;
        runs.push_back(r);
      }
  return runs;
}

bool has_note(const nlohmann::json& answer, const std::string& part) {
  for (const auto& n : answer["notes"])
    if (n.get<std::string>().find(part) != std::string::npos) return true;
  return false;
}

// Runs that report the curvature and the first-avalanche angle: both measurements enter the
// likelihood beside the angle (posterior.map.per_measurement names them). Runs stored before
// grancal kept them report neither: those measurements are left out, with a note.
TEST(PosteriorAnswer, CurvatureAndFirstAvalancheEnterWhenTheRunsReportThem) {
  ScratchDir dir("posterior-curvature");
  const CampaignSpec spec = drum_campaign_with_curvature(dir);
  const nlohmann::json with = posterior_answer(spec, grid_runs(true));
  int curvature = 0, avalanche = 0;
  for (const auto& m : with["posterior"]["map"]["per_measurement"]) {
    curvature += m["observable"] == "curvature" ? 1 : 0;
    avalanche += m["observable"] == "first_avalanche_angle" ? 1 : 0;
  }
  EXPECT_EQ(curvature, 1);
  EXPECT_EQ(avalanche, 1);
  EXPECT_FALSE(has_note(with, "no run of this campaign reports"));
  // curvature -0.025 +- 0.005 says rolling 0.25 +- 0.05 (curvature -0.1 rolling)
  const double rolling = with["posterior"]["map"]["params"]["rolling"].get<double>();
  EXPECT_NEAR(rolling, 0.25, 0.15);

  const nlohmann::json without = posterior_answer(spec, grid_runs(false));
  for (const auto& m : without["posterior"]["map"]["per_measurement"]) {
    EXPECT_NE(m["observable"], "curvature");
    EXPECT_NE(m["observable"], "first_avalanche_angle");
  }
  EXPECT_TRUE(has_note(without, "no run of this campaign reports the curvature"));
  EXPECT_TRUE(has_note(without, "no run of this campaign reports the first_avalanche_angle"));
}

}  // namespace
}  // namespace grancal::campaign
