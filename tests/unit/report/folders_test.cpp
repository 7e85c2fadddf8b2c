#include "grancal/report/folders.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "grancal/core/error.hpp"
#include "unit/report/test_util.hpp"

namespace grancal::report {
namespace {

TEST(ReadCsvColumns, ReadsNamedColumnsWithEmptyCellsAsNan) {
  test::ScratchDir d("csv");
  const auto f = d.write("series.csv", "time_s,angle_deg,label\n0,,\"a,b\"\n0.01,41.5,x\n");
  const Columns c = read_csv_columns(f);
  EXPECT_EQ(c.rows, 2u);
  EXPECT_EQ(c.names, (std::vector<std::string>{"time_s", "angle_deg", "label"}));
  EXPECT_TRUE(std::isnan(c.values.at("angle_deg")[0]));
  EXPECT_DOUBLE_EQ(c.values.at("angle_deg")[1], 41.5);
  EXPECT_EQ(c.find({"missing", "time_s"}), &c.values.at("time_s"));
  EXPECT_EQ(c.find({"missing"}), nullptr);
}

TEST(ReadCsvColumns, ARowOfTheWrongWidthNamesFileAndLine) {
  test::ScratchDir d("csv-bad");
  const auto f = d.write("series.csv", "a,b\n1,2\n3,4,5\n");
  try {
    read_csv_columns(f);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("series.csv:3: 3 cells, expected 2"), std::string::npos) << e.what();
  }
}

TEST(ReadJsonFile, MissingIsNulloptAndBrokenIsAnError) {
  test::ScratchDir d("json");
  EXPECT_FALSE(read_json_file(d.path() / "none.json").has_value());
  EXPECT_THROW(read_json_file(d.write("bad.json", "{\"a\": ")), Error);
  EXPECT_EQ(read_json_file(d.write("ok.json", "{\"a\": {\"b\": 2}}"))->at("a").at("b"), 2);
}

TEST(NumberAt, FollowsDottedPathsAndFallsBackToLaterKeys) {
  const nlohmann::json j = {{"angle_deg", {{"mean", 40.5}}}, {"rpm", 30}, {"regime", "rolling"}};
  EXPECT_DOUBLE_EQ(number_at(j, {"angle_deg.mean"}), 40.5);
  EXPECT_DOUBLE_EQ(number_at(j, {"speed_rpm", "rpm"}), 30.0);
  EXPECT_TRUE(std::isnan(number_at(j, {"regime"})));  // not a number
  EXPECT_TRUE(std::isnan(number_at(j, {"angle_deg.mean.x"})));
  EXPECT_EQ(find_at(j, "angle_deg.missing"), nullptr);
}

TEST(FolderKind, TellsRunsFromCampaignsFromNeither) {
  test::ScratchDir d("kind");
  std::filesystem::create_directories(d.path() / "empty");
  EXPECT_EQ(folder_kind(d.path() / "empty"), FolderKind::neither);
  EXPECT_EQ(folder_kind(d.path() / "absent"), FolderKind::neither);
  d.write("run/checkpoint.bin", "x");
  EXPECT_EQ(folder_kind(d.path() / "run"), FolderKind::run);
  d.write("cal/campaign.sqlite", "x");
  d.write("cal/summary.json", "{}");
  EXPECT_EQ(folder_kind(d.path() / "cal"), FolderKind::campaign);
}

}  // namespace
}  // namespace grancal::report
