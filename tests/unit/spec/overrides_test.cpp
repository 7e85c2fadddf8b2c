// `--set key=value` overrides: values typed as TOML, checked like the file, errors naming
// the override.
#include "grancal/spec/overrides.hpp"

#include <gtest/gtest.h>

#include "case_test_util.hpp"
#include "grancal/spec/case.hpp"

namespace grancal::spec {
namespace {

using testing::expect_override_error;
using testing::minimal_case;

constexpr double exact = 0.0;

TEST(CaseOverrides, NumberReplacesTheFileValue) {
  const CaseSpec c = parse_case(minimal_case, "case.toml", {"materials.pair.particle.particle.mu=0.75"});
  EXPECT_NEAR(c.materials.find_pair("particle", "particle")->mu, 0.75, exact);
  EXPECT_NEAR(c.materials.find_pair("particle", "wall")->mu, 0.5, exact);  // untouched
  // The location of an overridden value is the override itself.
  EXPECT_EQ(c.materials.find_pair("particle", "particle")->where.line, 16);  // the pair's table
}

TEST(CaseOverrides, LaterOverridesWinAndIntegersAreNumbers) {
  const CaseSpec c = parse_case(minimal_case, "case.toml", {"rotation.speed_rpm=10", "rotation.speed_rpm=50"});
  EXPECT_NEAR(c.rotation.speed_rpm, 50.0, exact);
  EXPECT_EQ(c.rotation.where_speed.file, "--set rotation.speed_rpm=50");
  EXPECT_EQ(c.rotation.where_speed.line, 0);
}

TEST(CaseOverrides, StringsQuotedOrBareAndBooleans) {
  const CaseSpec bare = parse_case(minimal_case, "case.toml", {"materials.rolling_model=cdt", "timestep.force=true"});
  EXPECT_EQ(bare.materials.rolling_model, RollingModel::cdt);
  EXPECT_TRUE(bare.timestep.force);
  const CaseSpec quoted = parse_case(minimal_case, "case.toml", {"materials.rolling_model=\"none\"", "case.name=\"run 7\""});
  EXPECT_EQ(quoted.materials.rolling_model, RollingModel::none);
  EXPECT_EQ(quoted.info.name, "run 7");
}

TEST(CaseOverrides, ArraysAndNewTables) {
  const CaseSpec c = parse_case(minimal_case, "case.toml",
                                {"gravity.acceleration_m_s2=[0, 0, -1.62]", "early_stop.standard_error_deg=0.2"});
  EXPECT_EQ(c.gravity.acceleration_m_s2, (Vec3{0.0, 0.0, -1.62}));
  EXPECT_TRUE(c.early_stop.enabled);
  EXPECT_NEAR(c.early_stop.standard_error_deg, 0.2, exact);
}

TEST(CaseOverrides, PairsMayBeNamedInEitherOrder) {
  const CaseSpec c = parse_case(minimal_case, "case.toml", {"materials.pair.wall.particle.mu=0.3"});
  EXPECT_NEAR(c.materials.find_pair("particle", "wall")->mu, 0.3, exact);
}

TEST(CaseOverrides, ArrayOfTablesEntriesByIndex) {
  const std::string text = testing::replace_line(
      4, "walls = \"mesh\"\n[[drum.mesh]]\nfile = \"a.stl\"\nrotates_with_drum = true\n"
         "[[drum.mesh]]\nfile = \"b.stl\"\nrotates_with_drum = false");
  const CaseSpec c = parse_case(text, "/cases/x.toml", {"drum.mesh[1].scale=0.001"});
  EXPECT_NEAR(c.drum.meshes[1].scale, 0.001, exact);
  EXPECT_NEAR(c.drum.meshes[0].scale, 1.0, exact);
  expect_override_error(text, {"drum.mesh[2].scale=1"}, "drum.mesh[2].scale=1", "'mesh[2]' does not exist (mesh has 2 entries)");
}

TEST(CaseOverrides, UnknownKeyNamesTheOverrideAndCloseMatches) {
  expect_override_error(minimal_case, {"materials.pair.particle.particle.muu=0.7"},
                        "materials.pair.particle.particle.muu=0.7",
                        "unknown key 'materials.pair.particle.particle.muu' (did you mean "
                        "'materials.pair.particle.particle.mu'");
  expect_override_error(minimal_case, {"materials.pairs.particle.particle.mu=0.7"},
                        "materials.pairs.particle.particle.mu=0.7",
                        "did you mean 'materials.pair.particle.particle.mu'");
  expect_override_error(minimal_case, {"rotation.speed=20"}, "rotation.speed=20",
                        "unknown key 'rotation.speed' (did you mean 'rotation.speed_rpm'");
}

TEST(CaseOverrides, TypeAndRangeErrorsNameTheOverride) {
  expect_override_error(minimal_case, {"drum.inner_diameter_m=abc"}, "drum.inner_diameter_m=abc",
                        "'drum.inner_diameter_m': expected a number, got a string");
  expect_override_error(minimal_case, {"timestep.force=1"}, "timestep.force=1", "expected a boolean");
  expect_override_error(minimal_case, {"materials.pair.particle.wall.restitution=2"},
                        "materials.pair.particle.wall.restitution=2", "expected a number in (0, 1], got 2");
  expect_override_error(minimal_case, {"fill.particle_count=100"}, "fill.particle_count=100",
                        "give exactly one of");
}

TEST(CaseOverrides, MalformedOverrides) {
  expect_override_error(minimal_case, {"rotation.speed_rpm"}, "rotation.speed_rpm", "expected key=value");
  expect_override_error(minimal_case, {"rotation.speed_rpm="}, "rotation.speed_rpm=", "expected key=value");
  expect_override_error(minimal_case, {"rotation..speed_rpm=1"}, "rotation..speed_rpm=1", "malformed key segment");
  expect_override_error(minimal_case, {"rotation.speed_rpm=1 2"}, "rotation.speed_rpm=1 2", "is not a TOML value");
  expect_override_error(minimal_case, {"drum.depth_m.x=1"}, "drum.depth_m.x=1", "'depth_m' is a value, not a table");
}

// Text after the value was dropped without a word (issue #16): a comment, a second value,
// a second key on a new line.
TEST(CaseOverrides, TextAfterTheValueIsRefused) {
  expect_override_error(minimal_case, {"rotation.speed_rpm=20 # was 30"}, "rotation.speed_rpm=20 # was 30",
                        "has text after its value");
  expect_override_error(minimal_case, {"rotation.speed_rpm=20, 30"}, "rotation.speed_rpm=20, 30", "more than one value");
  expect_override_error(minimal_case, {"rotation.speed_rpm=20\nseed = 4"}, "rotation.speed_rpm=20\nseed = 4",
                        "line break");
}

TEST(CaseValidKeys, ListsEveryKeyTheCaseAccepts) {
  const CaseSpec c = parse_case(minimal_case, "case.toml");
  const auto keys = valid_keys(c);
  const auto has = [&](const std::string& k) { return std::find(keys.begin(), keys.end(), k) != keys.end(); };
  EXPECT_TRUE(has("materials.pair.particle.particle.mu"));
  EXPECT_TRUE(has("materials.pair.particle.wall.mu_r"));
  EXPECT_TRUE(has("materials.types.wall.youngs_modulus_pa"));
  EXPECT_TRUE(has("rotation.speed_rpm"));
  EXPECT_TRUE(has("early_stop.standard_error_deg"));  // absent table, still settable
  EXPECT_TRUE(has("neighbor.skin_m"));
  EXPECT_FALSE(has("materials.pair.wall.wall.mu"));
  EXPECT_FALSE(has("fill.particle_count"));  // the unused alternative of fill_fraction
  EXPECT_FALSE(has("drum.mesh"));            // not used with analytic walls
  EXPECT_FALSE(has("particles.fractions_by"));
  EXPECT_TRUE(std::is_sorted(keys.begin(), keys.end()));
  // Every valid key is accepted by --set (here each written back with its current value).
  for (const char* k : {"materials.pair.particle.particle.mu=0.5", "neighbor.skin_m=0.001", "output.images=true"}) {
    EXPECT_NO_THROW(parse_case(minimal_case, "case.toml", {k})) << k;
  }
}

}  // namespace
}  // namespace grancal::spec
