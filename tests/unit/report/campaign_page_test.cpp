#include "grancal/report/campaign_page.hpp"

#include <gtest/gtest.h>

#include "grancal/campaign/job.hpp"
#include "grancal/campaign/store.hpp"
#include "grancal/core/error.hpp"
#include "unit/report/test_util.hpp"

namespace grancal::report {
namespace {

campaign::RunRecord record(int run, double rpm, std::vector<double> params, const std::string& status, double angle) {
  campaign::RunRecord r;
  r.run = run;
  r.point = (run + 1) / 2;
  r.rpm = rpm;
  r.params = std::move(params);
  r.status = status;
  r.angle = {angle, 0.5, 0.1, angle + 1, angle - 1, 20};
  r.regime = "rolling";
  r.steady_from_s = 0.1;
  r.wall_s = 1800;
  r.grancal_version = "test";
  if (status != "ok") r.message = "boom";
  return r;
}

void make_store(const test::ScratchDir& d, const std::vector<campaign::RunRecord>& runs) {
  campaign::Store s = campaign::Store::create(d.path() / "campaign.sqlite", "unit", "hash", {"rolling", "static"});
  for (const auto& r : runs) s.record(r);
}

TEST(CampaignPage, RunsWithoutAnAnswerYetShowRunsProgressAndCost) {
  test::ScratchDir d("campaign");
  make_store(d, {record(1, 10, {0.1, 0.5}, "ok", 35.0), record(2, 30, {0.1, 0.5}, "ok", 36.5),
                 record(3, 10, {0.9, 0.5}, "failed", 0)});
  std::filesystem::create_directories(campaign::run_dir(d.path(), 1));
  d.write("runs/run_0001/summary.json", R"({"threads": 3, "angle_deg": {"mean": 35.0, "stderr": 0.1}})");
  const std::string h = campaign_page_html(d.path());
  EXPECT_NE(h.find("there is no calibration.json"), std::string::npos);
  EXPECT_NE(h.find("1 failed"), std::string::npos);
  EXPECT_NE(h.find("<div class=\"value\">2.5 h</div>"), std::string::npos);  // CPU hours: (3 x 1800 + 1800 + 1800) s
  EXPECT_EQ(h.find("http-equiv=\"refresh\""), std::string::npos);
  const nlohmann::json plots = test::plots_of(h);
  EXPECT_EQ(test::layer_values(plots["angle_speed"], "runs").size(), 2u);  // the successful runs
  // run 1 has a folder and is linked; runs 2 and 3 have none and are not
  EXPECT_NE(h.find("href=\"runs/run_0001/report.html\""), std::string::npos);
  EXPECT_EQ(h.find("href=\"runs/run_0002/report.html\""), std::string::npos);
}

TEST(CampaignPage, InProgressThePageReloadsAndShowsTheMeasurements) {
  test::ScratchDir d("progress");
  make_store(d, {record(1, 10, {0.1, 0.5}, "ok", 35.0)});
  CampaignContext ctx;
  ctx.measured = {{10, 34.6, 0.5}, {30, 36.2, 0.5}};
  ctx.total = 18;
  ctx.running = 2;
  const std::string h = campaign_page_html(d.path(), ctx);
  EXPECT_NE(h.find("<meta http-equiv=\"refresh\" content=\"10\">"), std::string::npos);
  EXPECT_NE(h.find("In progress: 1 of 18 runs finished, 2 running"), std::string::npos);
  EXPECT_EQ(test::layer_values(test::plots_of(h)["angle_speed"], "measured").size(), 2u);
  ctx.complete = true;
  EXPECT_EQ(campaign_page_html(d.path(), ctx).find("http-equiv=\"refresh\""), std::string::npos);
}

// While the campaign runs, the answer of the runs so far (computed by the coordinator) takes
// the place of calibration.json's, and the status line says whose answer it is; a search's
// total is said as its budget. The last rewrite (complete) shows the written answer.
TEST(CampaignPage, InProgressItShowsTheAnswerOfTheRunsSoFar) {
  test::ScratchDir d("so-far");
  make_store(d, {record(1, 10, {0.1, 0.5}, "ok", 35.0), record(2, 30, {0.1, 0.5}, "ok", 36.5)});
  d.write("calibration.json", R"j({"analysis": {"identifiability": {"summary": "rolling pinned to 0.7-0.8 (95 %)",
    "lines": ["rolling pinned to 0.7-0.8 (95 %)"]}}})j");  // an earlier session's, stale
  CampaignContext ctx;
  ctx.total = 32;
  ctx.search = true;
  ctx.running = 2;
  ctx.answer_so_far = nlohmann::json::parse(R"j({"identifiability": {"summary": "rolling pinned to 0.2-0.4 (95 %)",
    "lines": ["rolling pinned to 0.2-0.4 (95 %)"]}})j");
  ctx.answer_so_far_runs = 2;
  const std::string h = campaign_page_html(d.path(), ctx);
  EXPECT_NE(h.find("In progress: 2 of at most 32 runs finished, 2 running."), std::string::npos);
  EXPECT_NE(h.find("the answer of the 2 runs finished so far"), std::string::npos);
  EXPECT_NE(h.find("rolling pinned to 0.2-0.4 (95 %)"), std::string::npos);
  EXPECT_EQ(h.find("rolling pinned to 0.7-0.8 (95 %)"), std::string::npos);
  ctx.complete = true;  // the answer written at the end is the one shown
  const std::string end = campaign_page_html(d.path(), ctx);
  EXPECT_NE(end.find("rolling pinned to 0.7-0.8 (95 %)"), std::string::npos);
  EXPECT_EQ(end.find("finished so far"), std::string::npos);
}

// calibration.json's identifiability gives each parameter's verdict twice: joined in
// "summary" and one by one in "lines" (with the trade-offs); the page says each once.
TEST(CampaignPage, TheIdentifiabilityStatementSaysEachVerdictOnce) {
  test::ScratchDir d("identifiability");
  make_store(d, {record(1, 10, {0.1, 0.5}, "ok", 35.0)});
  d.write("calibration.json", R"j({"analysis": {"identifiability": {
    "summary": "rolling pinned to 0.2-0.4 (95 %); static only bounded below, >= 0.3",
    "lines": ["rolling pinned to 0.2-0.4 (95 %)", "static only bounded below, >= 0.3",
              "rolling and static trade off (correlation -0.70)"]}}})j");
  const std::string h = campaign_page_html(d.path());
  auto count = [&](const std::string& what) {
    std::size_t n = 0;
    for (std::size_t at = h.find(what); at != std::string::npos; at = h.find(what, at + 1)) ++n;
    return n;
  };
  EXPECT_EQ(count("rolling pinned to 0.2-0.4 (95 %)"), 1u);
  EXPECT_EQ(count("static only bounded below"), 1u);
  EXPECT_EQ(count("trade off (correlation -0.70)"), 1u);
  d.write("calibration.json", R"j({"analysis": {"identifiability": {"summary": "rolling pinned to 0.2-0.4 (95 %)"}}})j");
  EXPECT_NE(campaign_page_html(d.path()).find("rolling pinned to 0.2-0.4 (95 %)"), std::string::npos);  // no lines: the summary
}

TEST(CampaignPage, NoFinishedRunGivesAPageThatSaysSo) {
  test::ScratchDir d("nothing");
  make_store(d, {});
  EXPECT_NE(campaign_page_html(d.path()).find("No run of this campaign has finished successfully"), std::string::npos);
}

TEST(CampaignPage, WritesThePagesOfRunFoldersThatLackOne) {
  test::ScratchDir d("write");
  make_store(d, {record(1, 10, {0.1, 0.5}, "ok", 35.0)});
  d.write("runs/run_0001/summary.json", R"({"angle_deg": {"mean": 35.0, "stderr": 0.1}, "simulated_s": 1})");
  EXPECT_EQ(write_campaign_page(d.path()), d.path() / "report.html");
  EXPECT_TRUE(std::filesystem::exists(d.path() / "runs/run_0001/report.html"));
}

}  // namespace
}  // namespace grancal::report
