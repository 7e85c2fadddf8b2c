#include "grancal/campaign/campaign_spec.hpp"

#include <gtest/gtest.h>

#include <algorithm>

#include "grancal/core/error.hpp"
#include "test_util.hpp"
#include "unit/photo/rendered_photo.hpp"

#include <cmath>
#include <opencv2/imgcodecs.hpp>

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

// The surface's curvature (kappa R) and the first-avalanche angle as further measurements of
// a drum campaign's condition; a synthetic experiment gives neither and refuses them.
TEST(CampaignSpec, ReadsCurvatureAndFirstAvalancheAnglesOfADrumCondition) {
  ScratchDir dir("spec-curvature");
  const std::string measured =
      "curvature = -0.05\ncurvature_uncertainty = 0.02\nfirst_avalanche_angle_deg = 41.0\nfirst_avalanche_uncertainty_deg = 2.0";
  std::string text = synthetic_campaign();
  text.replace(text.find("angle_deg = 33.0"), 16, "angle_deg = 33.0\n" + measured);
  const std::string drum = test::drum_campaign(measured);
  const CampaignSpec s = load_campaign(dir.write("drum.toml", drum));
  ASSERT_EQ(s.conditions[0].extra.size(), 2u);
  EXPECT_EQ(s.conditions[0].extra[0].observable, observable_curvature);
  EXPECT_DOUBLE_EQ(s.conditions[0].extra[0].value_deg, -0.05);
  EXPECT_DOUBLE_EQ(s.conditions[0].extra[0].uncertainty_deg, 0.02);
  EXPECT_EQ(s.conditions[0].extra[1].observable, observable_first_avalanche);
  EXPECT_DOUBLE_EQ(s.conditions[0].extra[1].value_deg, 41.0);
  EXPECT_EQ(observable_names()[observable_curvature], "curvature");
  EXPECT_NE(error_of(dir.write("synthetic.toml", text)).find("a synthetic experiment gives no curvature"), std::string::npos);
  std::string bad = drum;
  bad.replace(bad.find("curvature_uncertainty = 0.02"), 28, "curvature_uncertainty = 0.0");
  EXPECT_NE(error_of(dir.write("bad.toml", bad)).find("'curvature' needs 'curvature_uncertainty' (> 0)"), std::string::npos);
}

}  // namespace
}  // namespace grancal::campaign

namespace grancal::campaign {
namespace {

// Photos of beds at known angles give a condition's angle: the frames' mean, with
// uncertainty sqrt(stderr^2 + systematic^2), and the record of each frame.
TEST(CampaignSpec, ConditionAngleFromPhotos) {
  ScratchDir dir("spec-photos");
  std::filesystem::create_directories(dir.path() / "photos");
  const std::vector<double> angles = {30.0, 32.0, 31.0, 33.0};
  for (std::size_t k = 0; k < angles.size(); ++k) {
    grancal::testing::PhotoScene s;
    s.width = 400, s.height = 300, s.cx = 200, s.cy = 150, s.R = 120, s.grain_radius = 1.0, s.seed = k + 1;
    s.surface = grancal::testing::plane_surface(angles[k], s.R);
    ASSERT_TRUE(cv::imwrite((dir.path() / "photos" / ("p" + std::to_string(k) + ".png")).string(), grancal::testing::render_photo(s)));
  }
  std::string text = synthetic_campaign();
  text.replace(text.find("angle_deg = 33.0\nuncertainty_deg = 0.5"), 38, "photos = \"photos/*.png\"\nphoto_systematic_deg = 0.4");
  const CampaignSpec s = load_campaign(dir.write("c.toml", text));
  const Condition& c = s.conditions[0];
  ASSERT_TRUE(c.photos);
  EXPECT_NEAR(c.angle_deg, 31.5, 0.5);
  EXPECT_GT(c.photos->stderr_deg, 0.2);  // the exact angles' s.e. is 0.65 deg
  EXPECT_NEAR(*c.uncertainty_deg, std::hypot(c.photos->stderr_deg, 0.4), 1e-12);
  ASSERT_EQ(c.photos->record["frames"].size(), 4u);
  EXPECT_NE(c.photos->record["frames"][2]["source"].get<std::string>().find("p2.png"), std::string::npos);
  EXPECT_NEAR(c.photos->record["frames"][2]["angle_deg"].get<double>(), 31.0, 0.5);
  EXPECT_DOUBLE_EQ(c.photos->record["angle_deg"]["mean"].get<double>(), c.angle_deg);

  // a glob that matches nothing, photos with angle_deg, and no systematic: errors at the condition
  std::string none = text;
  none.replace(none.find("photos/*.png"), 12, "photos/*.jpg");
  const std::string msg = error_of(dir.write("none.toml", none));
  EXPECT_NE(msg.find("matches no file"), std::string::npos) << msg;
  EXPECT_NE(msg.find("none.toml:"), std::string::npos) << msg;
  std::string both = text;
  both.replace(both.find("photo_systematic_deg = 0.4"), 26, "photo_systematic_deg = 0.4\nangle_deg = 30");
  EXPECT_NE(error_of(dir.write("both.toml", both)).find("give neither"), std::string::npos);
  std::string bare = text;
  bare.replace(bare.find("photo_systematic_deg = 0.4"), 26, "");
  EXPECT_NE(error_of(dir.write("bare.toml", bare)).find("photo_systematic_deg"), std::string::npos);
}

}  // namespace
}  // namespace grancal::campaign
