#include "grancal/campaign/store.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sqlite3.h>
#include <sstream>

#include "grancal/campaign/job.hpp"
#include "grancal/core/error.hpp"
#include "test_util.hpp"

namespace grancal::campaign {
namespace {

using test::ScratchDir;

std::string bytes(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

RunRecord sample_run(int run) {
  RunRecord r;
  r.run = run;
  r.point = 7;
  r.rpm = 30;
  r.params = {0.75, 0.5};
  r.status = "ok";
  r.angle = {41.2, 0.8, 0.16, 43.0, 39.5, 25};
  r.regime = "rolling";
  r.steady_from_s = 0.5;
  r.wall_s = 12.5;
  r.particles = 20355;
  r.bed_reused = true;
  r.grancal_version = "0.1.0";
  return r;
}

TEST(Store, RoundTripsRunsInRunOrder) {
  ScratchDir dir("store-roundtrip");
  Store s = Store::create(dir.path() / "c.sqlite", "unit", "abc", {"rolling", "static"});
  s.record(sample_run(5));
  s.record(sample_run(2));
  const std::vector<RunRecord> runs = s.runs();
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_EQ(runs[0].run, 2);
  EXPECT_EQ(runs[1].point, 7);
  EXPECT_EQ(runs[1].params, (std::vector<double>{0.75, 0.5}));
  EXPECT_DOUBLE_EQ(runs[1].angle.stderr_, 0.16);
  EXPECT_EQ(runs[1].angle.samples, 25);
  EXPECT_EQ(runs[1].regime, "rolling");
  EXPECT_EQ(runs[1].particles, 20355);
  EXPECT_TRUE(runs[1].bed_reused);
}

// The curvature and first-avalanche angle of a run are stored; NaN (unknown) reads back as NaN.
TEST(Store, KeepsTheCurvatureAndTheFirstAvalancheAngle) {
  ScratchDir dir("store-observables");
  Store s = Store::create(dir.path() / "c.sqlite", "unit", "abc", {"rolling", "static"});
  RunRecord r = sample_run(1);
  r.curvature = -0.043;
  r.first_avalanche_deg = 52.5;
  s.record(r);
  s.record(sample_run(2));  // neither known
  const std::vector<RunRecord> runs = s.runs();
  EXPECT_DOUBLE_EQ(runs[0].curvature, -0.043);
  EXPECT_DOUBLE_EQ(runs[0].first_avalanche_deg, 52.5);
  EXPECT_TRUE(std::isnan(runs[1].curvature));
  EXPECT_TRUE(std::isnan(runs[1].first_avalanche_deg));
}

// A database written before those columns existed is read with NaN for them, and resuming it
// adds the columns, so that its new runs keep them and its old rows stay as they were.
TEST(Store, ADatabaseFromBeforeTheCurvatureColumnIsReadAndResumed) {
  ScratchDir dir("store-older");
  const auto file = dir.path() / "c.sqlite";
  {
    Store s = Store::create(file, "unit", "abc", {"rolling", "static"});
    s.record(sample_run(1));
  }
  {  // drop the later columns: the table as the first schema made it
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    for (const char* sql : {"ALTER TABLE runs DROP COLUMN curvature", "ALTER TABLE runs DROP COLUMN first_avalanche_deg"})
      ASSERT_EQ(sqlite3_exec(db, sql, nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    sqlite3_close(db);
  }
  {
    const std::vector<RunRecord> old = Store::open_read_only(file).runs();
    ASSERT_EQ(old.size(), 1u);
    EXPECT_DOUBLE_EQ(old[0].angle.mean, 41.2);
    EXPECT_TRUE(std::isnan(old[0].curvature));
  }
  Store resumed = Store::open_for_resume(file, "abc");
  RunRecord r = sample_run(2);
  r.curvature = 0.01;
  resumed.record(r);
  const std::vector<RunRecord> runs = resumed.runs();
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_TRUE(std::isnan(runs[0].curvature));
  EXPECT_DOUBLE_EQ(runs[1].curvature, 0.01);
}

// The sets handed out are kept by number with their parameters to full precision, once each;
// a database from before the table reads no sets, and gets the table when it is resumed.
TEST(Store, KeepsTheSetsHandedOutAndGivesAnOlderDatabaseTheTable) {
  ScratchDir dir("store-sets");
  const auto file = dir.path() / "c.sqlite";
  {
    Store s = Store::create(file, "unit", "abc", {"rolling", "static"});
    s.record_set(2, {0.18419932934810357, 0.33671953233980495});
    s.record_set(1, {0.959, 0.159});
    s.record_set(2, {0.5, 0.5});  // already there: kept as it was
    const std::vector<StoredSet> sets = s.sets();
    ASSERT_EQ(sets.size(), 2u);
    EXPECT_EQ(sets[0].point, 1);
    EXPECT_EQ(sets[1].point, 2);
    EXPECT_EQ(sets[1].params, (std::vector<double>{0.18419932934810357, 0.33671953233980495}));
  }
  {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "DROP TABLE sets", nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(db);
    sqlite3_close(db);
  }
  EXPECT_TRUE(Store::open_read_only(file).sets().empty());
  Store resumed = Store::open_for_resume(file, "abc");
  EXPECT_TRUE(resumed.sets().empty());
  resumed.record_set(3, {0.25, 0.75});
  ASSERT_EQ(resumed.sets().size(), 1u);
  EXPECT_EQ(resumed.sets()[0].point, 3);
}

// A run that never became steady: its summary.json has "steady_from_s": null. It is a
// finished run (status ok), stored with a NULL steady_from_s that reads back as NaN.
TEST(Store, ARunThatNeverBecameSteadyIsRecordedAsOk) {
  Job job;
  job.run = 3;
  job.point = 2;
  job.rpm = 20;
  job.params = {0.1, 0.5};
  JobOutcome outcome;
  outcome.ok = true;
  outcome.summary = nlohmann::json::parse(R"({"angle_deg": {"mean": 25.6, "std": 5.6, "stderr": 1.8, "upper": 21.7,
      "lower": 28.7, "samples": 301}, "regime": "rolling", "steady_from_s": null, "simulated_s": 3.0,
      "particles": 2000, "lost_particles": 0})");
  const RunRecord r = record_from_outcome(job, outcome);
  EXPECT_EQ(r.status, "ok") << r.message;
  EXPECT_TRUE(std::isnan(r.steady_from_s));
  ScratchDir dir("store-unsteady");
  Store s = Store::create(dir.path() / "c.sqlite", "unit", "abc", {"rolling", "static"});
  s.record(r);
  s.record(sample_run(4));  // steady from 0.5 s
  ASSERT_EQ(s.runs().size(), 2u);
  EXPECT_TRUE(std::isnan(s.runs()[0].steady_from_s));
  EXPECT_DOUBLE_EQ(s.runs()[0].angle.mean, 25.6);
  EXPECT_DOUBLE_EQ(s.runs()[1].steady_from_s, 0.5);
}

// A run's curvature comes from summary.json's features, its first-avalanche angle from the
// top level; null or absent (a synthetic run, an older summary) gives NaN.
TEST(Store, ARunsCurvatureAndFirstAvalancheComeFromItsSummary) {
  Job job;
  job.run = 1;
  JobOutcome outcome;
  outcome.ok = true;
  outcome.summary = nlohmann::json::parse(R"({"angle_deg": {"mean": 45.1, "std": 1, "stderr": 0.3, "upper": 40,
      "lower": 48, "samples": 40}, "features": {"curvature_normalized": -0.049}, "first_avalanche_angle_deg": 53.1})");
  const RunRecord r = record_from_outcome(job, outcome);
  EXPECT_EQ(r.status, "ok") << r.message;
  EXPECT_DOUBLE_EQ(r.curvature, -0.049);
  EXPECT_DOUBLE_EQ(r.first_avalanche_deg, 53.1);
  outcome.summary["features"]["curvature_normalized"] = nullptr;
  outcome.summary.erase("first_avalanche_angle_deg");
  const RunRecord none = record_from_outcome(job, outcome);
  EXPECT_EQ(none.status, "ok") << none.message;
  EXPECT_TRUE(std::isnan(none.curvature));
  EXPECT_TRUE(std::isnan(none.first_avalanche_deg));
}

TEST(Store, ARetriedRunReplacesItsRow) {
  ScratchDir dir("store-replace");
  Store s = Store::create(dir.path() / "c.sqlite", "unit", "abc", {"rolling", "static"});
  RunRecord r = sample_run(3);
  r.status = "failed";
  s.record(r);
  s.record(sample_run(3));
  ASSERT_EQ(s.runs().size(), 1u);
  EXPECT_EQ(s.runs()[0].status, "ok");
}

TEST(Store, ResumeFindsTheRunsOfTheSameDefinition) {
  ScratchDir dir("store-resume");
  {
    Store s = Store::create(dir.path() / "c.sqlite", "unit", "abc", {"rolling", "static"});
    s.record(sample_run(1));
  }
  Store again = Store::open_for_resume(dir.path() / "c.sqlite", "abc");
  EXPECT_EQ(again.runs().size(), 1u);
}

TEST(Store, CreatingOverAnExistingDatabaseIsRefused) {
  ScratchDir dir("store-exists");
  { Store s = Store::create(dir.path() / "c.sqlite", "unit", "abc", {"a"}); }
  EXPECT_THROW(Store::create(dir.path() / "c.sqlite", "unit", "abc", {"a"}), Error);
}

TEST(Store, ResumeWithAnotherCampaignIsRefusedAndLeavesTheFileUntouched) {
  ScratchDir dir("store-other");
  const auto file = dir.path() / "c.sqlite";
  {
    Store s = Store::create(file, "unit", "abc", {"rolling", "static"});
    s.record(sample_run(1));
  }
  const std::string before = bytes(file);
  try {
    Store::open_for_resume(file, "def");
    FAIL() << "a database of another campaign was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("another campaign"), std::string::npos) << e.what();
  }
  EXPECT_EQ(bytes(file), before);
  EXPECT_THROW(Store::open_for_resume(dir.path() / "missing.sqlite", "abc"), Error);
}

// A database row damaged by hand or by a disk (issue #16) was reported as an "internal
// error" with the JSON library's text; it names the database, the run and the column.
TEST(Store, ADamagedParametersRowNamesTheRunAndColumn) {
  ScratchDir dir("store-damaged");
  const auto file = dir.path() / "c.sqlite";
  {
    Store s = Store::create(file, "unit", "abc", {"rolling", "static"});
    s.record(sample_run(5));
  }
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(file.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "UPDATE runs SET parameters = '{\"rolling\": 0.7' WHERE run = 5", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(db);
  Store again = Store::open_for_resume(file, "abc");
  try {
    again.runs();
    ADD_FAILURE() << "a damaged row was read";
  } catch (const Error& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("run 5: damaged 'parameters' column"), std::string::npos) << m;
    EXPECT_EQ(m.find("json.exception"), std::string::npos) << m;
  }
}

}  // namespace
}  // namespace grancal::campaign
