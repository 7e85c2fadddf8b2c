#include "grancal/campaign/campaign_spec.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "grancal/core/error.hpp"
#include "test_util.hpp"

namespace grancal::campaign {
namespace {

using test::ScratchDir;
using test::synthetic_campaign;

std::string error_of(const std::filesystem::path& file) {
  try {
    load_campaign(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(CampaignSpec, ReadsParametersConditionsAndDesign) {
  ScratchDir dir("spec-read");
  const CampaignSpec s = load_campaign(dir.write("c.toml", synthetic_campaign()));
  ASSERT_EQ(s.parameters.size(), 2u);
  EXPECT_EQ(s.parameters[0].name, "rolling");
  EXPECT_EQ(s.parameters[0].tied, std::vector<std::string>{"materials.pair.particle.wall.mu_r"});
  EXPECT_EQ(s.parameters[1].levels.size(), 5u);
  EXPECT_DOUBLE_EQ(s.parameters[1].hi, 1.0);
  ASSERT_EQ(s.conditions.size(), 2u);
  EXPECT_DOUBLE_EQ(s.conditions[1].rpm, 20.0);
  EXPECT_DOUBLE_EQ(*s.conditions[1].uncertainty_deg, 0.5);
  EXPECT_EQ(s.design.kind, DesignKind::full_factorial);
  EXPECT_EQ(s.experiment.kind, ExperimentKind::synthetic);
  EXPECT_EQ(s.seed, 3u);
}

TEST(CampaignSpec, UnknownKeyIsRefusedWithItsLine) {
  ScratchDir dir("spec-unknown");
  const std::string text = synthetic_campaign("\n[design]\nkind = \"full_factorial\"\nlevel = 3\n");
  const std::string msg = error_of(dir.write("c.toml", text));
  EXPECT_NE(msg.find("unknown key 'design.level'"), std::string::npos) << msg;
  const auto line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(text.find("level = 3")), '\n');
  EXPECT_NE(msg.find("c.toml:" + std::to_string(line)), std::string::npos) << msg;
}

TEST(CampaignSpec, FrictionBelowZeroIsRefused) {
  ScratchDir dir("spec-friction");
  std::string text = synthetic_campaign();
  text.replace(text.find("levels = [0, 0.25"), 17, "levels = [-0.1, 0.25");
  EXPECT_NE(error_of(dir.write("c.toml", text)).find("below 0"), std::string::npos);
}

TEST(CampaignSpec, RestitutionOutsideUnitIntervalIsRefused) {
  ScratchDir dir("spec-restitution");
  const std::string extra = "\n[[parameter]]\nname = \"e\"\nkey = \"materials.pair.particle.particle.restitution\"\nlevels = [0.5, 1.2]\n";
  EXPECT_NE(error_of(dir.write("c.toml", synthetic_campaign(extra))).find("outside (0, 1]"), std::string::npos);
}

TEST(CampaignSpec, MeasurementWithoutUncertaintyIsRefusedWhenTheRegionNeedsIt) {
  ScratchDir dir("spec-uncertainty");
  std::string text = synthetic_campaign();
  text.erase(text.rfind("uncertainty_deg = 0.5"), 21);
  EXPECT_NE(error_of(dir.write("c.toml", text)).find("uncertainty_deg is required"), std::string::npos);
  EXPECT_NO_THROW(load_campaign(dir.write("d.toml", text + "\n[answer]\nacceptable_region = false\n")));
}

TEST(CampaignSpec, SpeedIsAConditionNotAParameter) {
  ScratchDir dir("spec-speed");
  const std::string extra = "\n[[parameter]]\nname = \"n\"\nkey = \"rotation.speed_rpm\"\nlevels = [10, 20]\n";
  EXPECT_NE(error_of(dir.write("c.toml", synthetic_campaign(extra))).find("condition"), std::string::npos);
}

TEST(CampaignSpec, DefinitionHashFollowsTheRunsNotTheAnalysis) {
  ScratchDir dir("spec-hash");
  const std::string base = definition_hash(load_campaign(dir.write("a.toml", synthetic_campaign())));
  EXPECT_EQ(base.size(), 16u);
  EXPECT_EQ(base, definition_hash(load_campaign(dir.write("b.toml", synthetic_campaign()))));
  // the analysis settings do not change which runs are made ...
  EXPECT_EQ(base, definition_hash(load_campaign(dir.write("c.toml", synthetic_campaign("\n[answer]\ncoverage_sigma = 2.0\n")))));
  // ... the experiment does
  std::string other = synthetic_campaign();
  other.replace(other.find("0.1*rpm"), 7, "0.2*rpm");
  EXPECT_NE(base, definition_hash(load_campaign(dir.write("d.toml", other))));
}

// The sequential design as written: its keys, its default start design, and the refusal of
// a budget below the start design (with the file's name and the design's line).
TEST(CampaignSpec, ReadsASequentialDesign) {
  ScratchDir dir("spec-seq");
  const CampaignSpec s = load_campaign(dir.write("s.toml", synthetic_campaign("\n[design]\nkind = \"sequential\"\nbudget = 12\nbatch = 2\n")));
  EXPECT_EQ(s.design.kind, DesignKind::sequential);
  EXPECT_EQ(s.design.initial_points, 6);
  EXPECT_EQ(s.design.budget, 12);
  EXPECT_EQ(s.design.batch, 2);
  const std::string e = error_of(dir.write("t.toml", synthetic_campaign("\n[design]\nkind = \"sequential\"\ninitial_points = 8\nbudget = 5\n")));
  EXPECT_NE(e.find("t.toml:"), std::string::npos) << e;
  EXPECT_NE(e.find("smaller than the start design"), std::string::npos) << e;
  // a surrogate-search key is not a sequential one
  EXPECT_NE(error_of(dir.write("u.toml", synthetic_campaign("\n[design]\nkind = \"sequential\"\npatience = 3\n"))).find("unknown key"),
            std::string::npos);
}

// A sequential campaign's stored runs stay valid when the budget or the measurements change:
// its definition hash ignores them (a fixed design's does not ignore its levels).
TEST(CampaignSpec, SequentialHashIgnoresBudgetAndMeasurements) {
  ScratchDir dir("spec-seq-hash");
  const std::string design = "\n[design]\nkind = \"sequential\"\nbudget = 12\n";
  const std::string base = definition_hash(load_campaign(dir.write("a.toml", synthetic_campaign(design))));
  std::string more = design;
  more.replace(more.find("12"), 2, "20");
  EXPECT_EQ(base, definition_hash(load_campaign(dir.write("b.toml", synthetic_campaign(more)))));
  std::string measured = synthetic_campaign(design);
  measured.replace(measured.find("33.0"), 4, "34.5");
  EXPECT_EQ(base, definition_hash(load_campaign(dir.write("c.toml", measured))));
}

// Upper and lower angles as further measurements of a condition, each with its uncertainty.
TEST(CampaignSpec, ReadsUpperAndLowerAnglesOfACondition) {
  ScratchDir dir("spec-extra");
  std::string text = synthetic_campaign();
  text.replace(text.find("angle_deg = 33.0"), 16, "angle_deg = 33.0\nupper_angle_deg = 40.0\nupper_uncertainty_deg = 1.5");
  const CampaignSpec s = load_campaign(dir.write("a.toml", text));
  ASSERT_EQ(s.conditions[0].extra.size(), 1u);
  EXPECT_EQ(s.conditions[0].extra[0].observable, 1);
  EXPECT_DOUBLE_EQ(s.conditions[0].extra[0].value_deg, 40.0);
  EXPECT_DOUBLE_EQ(s.conditions[0].extra[0].uncertainty_deg, 1.5);
  std::string bad = synthetic_campaign();
  bad.replace(bad.find("angle_deg = 33.0"), 16, "angle_deg = 33.0\nlower_angle_deg = 30.0");
  EXPECT_NE(error_of(dir.write("b.toml", bad)).find("lower_uncertainty_deg"), std::string::npos);
}

}  // namespace
}  // namespace grancal::campaign
