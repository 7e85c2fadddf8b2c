// The strict table reader's helpers: edit distance, close matches, ranges.
#include "grancal/spec/toml_reader.hpp"

#include <gtest/gtest.h>

namespace grancal::spec::detail {
namespace {

TEST(EditDistance, ClassicLevenshteinValues) {
  EXPECT_EQ(edit_distance("kitten", "sitting"), 3u);  // 2 substitutions + 1 insertion
  EXPECT_EQ(edit_distance("", "abc"), 3u);
  EXPECT_EQ(edit_distance("mu", "mu"), 0u);
  EXPECT_EQ(edit_distance("mu", "mu_r"), 2u);
}

TEST(CloseMatches, ClosestFirstAndFarOnesLeftOut) {
  const std::set<std::string> keys = {"rotation.speed_rpm", "rotation.ramp_up_s", "drum.depth_m"};
  const auto m = close_matches("rotation.sped_rpm", keys);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], "rotation.speed_rpm");
  EXPECT_TRUE(close_matches("gravity", keys).empty());
}

TEST(Ranges, OpenAndClosedEnds) {
  EXPECT_TRUE(unit_open_closed.contains(1.0));
  EXPECT_FALSE(unit_open_closed.contains(0.0));
  EXPECT_FALSE(poisson.contains(0.5));
  EXPECT_TRUE(poisson.contains(-0.99));
  EXPECT_FALSE(positive.contains(std::numeric_limits<double>::infinity()));
  EXPECT_FALSE(non_negative.contains(std::numeric_limits<double>::quiet_NaN()));
  EXPECT_TRUE(non_negative.contains(0.0));
}

TEST(TableReader, SourceLocationsOfOverridesNameTheOverride) {
  toml::table t = toml::parse(std::string_view("v = 1"), std::string_view("--set a.b=1"));
  const Where w = to_where(t.get("v")->source(), "file.toml");
  EXPECT_EQ(w.file, "--set a.b=1");
  EXPECT_EQ(w.line, 0);
  toml::table f = toml::parse(std::string_view("\n  v = 1"), std::string_view("file.toml"));
  const Where wf = to_where(f.get("v")->source(), "other.toml");
  EXPECT_EQ(wf.file, "file.toml");
  EXPECT_EQ(wf.line, 2);
  EXPECT_EQ(wf.column, 7);
}

}  // namespace
}  // namespace grancal::spec::detail
