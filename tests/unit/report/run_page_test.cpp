#include "grancal/report/run_page.hpp"

#include <gtest/gtest.h>

#include "grancal/core/error.hpp"
#include "grancal/report/report.hpp"
#include "unit/report/test_util.hpp"

namespace grancal::report {
namespace {

constexpr const char* kSummary = R"({"case": "unit-drum", "particles": 2000, "lost_particles": 0, "rpm": 30, "froude": 0.03,
  "critical_rpm": 172.7, "dt_s": 7.6e-6, "dt_over_rayleigh": 0.25, "rayleigh_time_s": 3.04e-5, "steps_per_contact": 40,
  "simulated_s": 0.05, "wall_s": 12.0, "particle_steps_per_s": 2.1e6, "threads": 2, "mean_drive_torque_nm": 0.0012,
  "angle_deg": {"mean": 41.2, "std": 0.8, "stderr": 0.16, "upper": 43.0, "lower": 39.5, "samples": 3, "all_samples": 5},
  "steady": true, "steady_from_s": 0.02, "regime": "rolling",
  "regime_features": {"froude": 0.03, "wall_slip": 0.1, "avalanches": 0}})";

constexpr const char* kSeries =
    "time_s,kinetic_translational_j,kinetic_rotational_j,contacts,drive_torque_nm,angle_deg\n"
    "0,1e-5,1e-6,100,0.001,\n0.01,2e-5,2e-6,110,0.0011,40.5\n0.02,2e-5,2e-6,111,0.0012,41\n"
    "0.03,2e-5,2e-6,112,0.0012,41.4\n0.04,2e-5,2e-6,113,0.0013,41.2\n";

TEST(RunPage, AFinishedRunShowsItsAngleSeriesAndWindow) {
  test::ScratchDir d("run");
  d.write("summary.json", kSummary);
  d.write("series.csv", kSeries);
  d.write("case.toml", "[case]\nname = \"unit-drum\"\n\n[materials.pair.particle.particle]\nmu = 0.5\nmu_r = 0.3\n");
  const std::string h = run_page_html(d.path());
  EXPECT_NE(h.find("Finished: dynamic angle of repose 41.20 ± 0.16°"), std::string::npos);
  EXPECT_NE(h.find("particle.particle.mu_r"), std::string::npos);  // the case table, flattened
  EXPECT_NE(h.find("wall_slip"), std::string::npos);               // the regime's features
  const nlohmann::json plots = test::plots_of(h);
  ASSERT_TRUE(plots.contains("angle") && plots.contains("energy") && plots.contains("torque"));
  EXPECT_EQ(test::layer_values(plots["angle"], "angle").size(), 4u);  // rows with an angle
  const nlohmann::json w = test::layer_values(plots["angle"], "band");
  ASSERT_EQ(w.size(), 1u);
  EXPECT_DOUBLE_EQ(w[0]["t0"].get<double>(), 0.02);
  EXPECT_DOUBLE_EQ(w[0]["t1"].get<double>(), 0.05);
  EXPECT_DOUBLE_EQ(w[0]["lo"].get<double>(), 41.2 - 0.16);
  EXPECT_DOUBLE_EQ(w[0]["hi"].get<double>(), 41.2 + 0.16);
  EXPECT_EQ(test::layer_values(plots["energy"], "series").size(), 10u);  // 2 series x 5 rows
  EXPECT_EQ(write_report(d.path()), d.path() / "report.html");
  EXPECT_TRUE(std::filesystem::exists(d.path() / "report.html"));
}

// schema 2 (docs/OUTPUTS.md): the window is named, every angle sample is in angle.csv, the
// torque is in N_m and the regime's features under "features"
TEST(RunPage, ASchemaTwoFolderUsesItsWindowAndAngleSeries) {
  test::ScratchDir d("schema2");
  nlohmann::json s = nlohmann::json::parse(kSummary);
  s.erase("regime_features");
  s.erase("mean_drive_torque_nm");
  s["schema_version"] = 2;
  s["steady"] = false;
  s["steady_from_s"] = nullptr;
  s["window"] = {{"rule", "first_avalanche_plus_settle"}, {"from_s", 0.015}, {"to_s", 0.045}, {"samples", 3},
                 {"note", "from the first avalanche + 0.1 s"}};
  s["mean_drive_torque_N_m"] = 0.0021;
  s["features"] = {{"resting_share", 0.25}};
  d.write("summary.json", s.dump());
  d.write("series.csv", "time_s,kinetic_translational_j,kinetic_rotational_j,contacts,drive_torque_N_m,angle_deg\n"
                        "0,1e-5,1e-6,100,0.002,\n0.02,2e-5,2e-6,110,0.0022,40.5\n0.04,2e-5,2e-6,110,0.0021,41\n");
  d.write("angle.csv", "time_s,angle_deg,upper_deg\n0.005,39,40\n0.015,40,41\n0.025,41,42\n0.035,42,43\n0.045,41,42\n0.055,40,41\n");
  const std::string h = run_page_html(d.path());
  EXPECT_NE(h.find("mean over from the first avalanche + 0.1 s"), std::string::npos);
  EXPECT_NE(h.find("resting_share"), std::string::npos);
  const nlohmann::json plots = test::plots_of(h);
  EXPECT_EQ(test::layer_values(plots["angle"], "angle").size(), 6u);  // angle.csv, not series.csv
  const nlohmann::json band = test::layer_values(plots["angle"], "band");
  ASSERT_EQ(band.size(), 1u);
  EXPECT_DOUBLE_EQ(band[0]["t0"].get<double>(), 0.015);
  EXPECT_DOUBLE_EQ(band[0]["t1"].get<double>(), 0.045);
  EXPECT_EQ(test::layer_values(plots["angle"], "window").size(), 1u);  // a named window is shaded
  EXPECT_EQ(test::layer_values(plots["torque"], "torque").size(), 3u);
  EXPECT_DOUBLE_EQ(test::layer_values(plots["torque"], "mean")[0]["mean"].get<double>(), 0.0021);
}

TEST(RunPage, AnInterruptedRunSaysSoAndShowsWhatExists) {
  test::ScratchDir d("interrupted");
  d.write("checkpoint.bin", "x");
  d.write("series.csv", kSeries);
  const std::string h = run_page_html(d.path());
  EXPECT_NE(h.find("Interrupted: the run stopped before the end"), std::string::npos);
  EXPECT_NE(h.find("grancal run --resume"), std::string::npos);
  EXPECT_TRUE(test::plots_of(h).contains("angle"));
}

TEST(RunPage, AFailedRunGivesTheReasonAndBrokenFilesAreListed) {
  test::ScratchDir d("failed");
  d.write("summary.json", "{\"case\": ");
  d.write("series.csv", "time_s,angle_deg\n0,1,2\n");
  const std::string h = run_page_html(d.path(), {"particles left the drum"});
  EXPECT_NE(h.find("The run failed: particles left the drum"), std::string::npos);
  EXPECT_NE(h.find("summary.json: not valid JSON"), std::string::npos);
  EXPECT_NE(h.find("series.csv:2: 3 cells, expected 2"), std::string::npos);
}

TEST(RunPage, AnOlderSummaryWithoutTheAngleStillGivesAPage) {
  test::ScratchDir d("older");
  d.write("summary.json", R"({"particles": 10, "angle_deg": null, "regime": null})");
  const std::string h = run_page_html(d.path());
  EXPECT_NE(h.find("Finished, but no angle of repose was measured"), std::string::npos);
  EXPECT_NE(h.find("No angle.csv or series.csv"), std::string::npos);
}

TEST(WriteReport, RefusesAFolderThatIsNeitherARunNorACampaign) {
  test::ScratchDir d("neither");
  d.write("notes.txt", "x");
  try {
    write_report(d.path());
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("neither a run folder"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(std::filesystem::exists(d.path() / "report.html"));
  EXPECT_THROW(write_report(d.path() / "absent"), Error);
}

}  // namespace
}  // namespace grancal::report
