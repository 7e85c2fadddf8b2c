#include "grancal/campaign/store.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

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

}  // namespace
}  // namespace grancal::campaign
