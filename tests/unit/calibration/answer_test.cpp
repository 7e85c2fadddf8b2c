#include "grancal/calibration/answer.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "grancal/calibration/design.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/random.hpp"
#include "synthetic_drum.hpp"

namespace grancal::calibration {
namespace {

using testing::drum_speeds;
using testing::measured_sigma;
using testing::synthetic_angle;
using testing::true_mu;
using testing::true_mu_r;

// The thesis's campaign on the synthetic drum: Table 4's 5 x 5 factorial (here factor 1 =
// sliding mu, factor 2 = rolling mu_r, levels 0..1 by 0.25) at each of five speeds. Each
// simulated angle carries seeded scatter of 0.05 deg, reported as its standard error, as a
// time-averaged DEM angle would.
constexpr double simulated_stderr = 0.05;
std::vector<Observation> factorial_campaign() {
  const std::vector<double> levels = {0.0, 0.25, 0.5, 0.75, 1.0};
  Random rng(2022);
  std::vector<Observation> obs;
  for (double rpm : drum_speeds)
    for (const DesignPoint& p : full_factorial({{"mu", levels}, {"mu_r", levels}})) {
      const double angle = synthetic_angle(p.values[0], p.values[1], rpm) + simulated_stderr * rng.normal();
      obs.push_back({p.values, rpm, angle, simulated_stderr, p.run});
    }
  return obs;
}

std::vector<Measurement> measurements() {
  std::vector<Measurement> m;
  for (double rpm : drum_speeds) m.push_back({rpm, synthetic_angle(true_mu, true_mu_r, rpm), measured_sigma});
  return m;
}

AnswerOptions options() {
  AnswerOptions o;
  o.parameter_names = {"mu", "mu_r"};
  o.bounds = {{0.0, 1.0}, {0.0, 1.0}};
  return o;
}

class SyntheticAnswer : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { answer = new nlohmann::json(analyse(factorial_campaign(), measurements(), options())); }
  static void TearDownTestSuite() { delete answer; }
  static nlohmann::json* answer;
};
nlohmann::json* SyntheticAnswer::answer = nullptr;

TEST_F(SyntheticAnswer, BestOverallRecoversKnownOptimum) {
  const auto& best = (*answer)["best_overall"];
  // The surrogate interpolates the 0.25-spaced grid; the minimiser of
  // sum_c ((pred_c - meas_c) / u_c)^2 lands within 0.02 of the true (mu, mu_r).
  EXPECT_NEAR(best["params"]["mu"].get<double>(), true_mu, 0.02);
  EXPECT_NEAR(best["params"]["mu_r"].get<double>(), true_mu_r, 0.02);
  EXPECT_LT(best["weighted_error"].get<double>(), 0.1);  // deg, far below the 0.3 deg measurement sigma
  ASSERT_EQ(best["per_condition"].size(), 5u);
  for (const auto& c : best["per_condition"]) {
    EXPECT_TRUE(c["within_uncertainty"].get<bool>());
    EXPECT_NEAR(c["predicted"].get<double>(), c["measured"].get<double>(), 0.1);
    EXPECT_FALSE(c["nearest_simulated"].is_null());
  }
}

TEST_F(SyntheticAnswer, AcceptableRegionContainsTheTruth) {
  const auto& region = (*answer)["acceptable_region"];
  EXPECT_TRUE(region["contains_best"].get<bool>());
  EXPECT_GT(region["count"].get<int>(), 0);
  EXPECT_LT(region["fraction"].get<double>(), 0.1);  // the five speeds pin the pair down
  EXPECT_EQ(region["grid_points"].get<int>(), 41 * 41);
  const auto& mu = region["ranges"]["mu"];
  const auto& mu_r = region["ranges"]["mu_r"];
  EXPECT_LE(mu[0].get<double>(), true_mu);
  EXPECT_GE(mu[1].get<double>(), true_mu);
  EXPECT_LE(mu_r[0].get<double>(), true_mu_r);
  EXPECT_GE(mu_r[1].get<double>(), true_mu_r);
  // the true point's nearest grid node (0.625, 0.375) is itself acceptable
  bool found = false;
  for (const auto& p : region["points"])
    found = found || (std::fabs(p[0].get<double>() - 0.625) < 1e-12 && std::fabs(p[1].get<double>() - 0.375) < 1e-12);
  EXPECT_TRUE(found);
}

TEST_F(SyntheticAnswer, PerConditionBestIsTheClosestSimulatedRun) {
  const auto obs = factorial_campaign();
  const auto meas = measurements();
  const auto& rows = (*answer)["per_condition_best"];
  ASSERT_EQ(rows.size(), meas.size());
  for (std::size_t c = 0; c < meas.size(); ++c) {
    const Observation* best = nullptr;
    for (const Observation& o : obs)
      if (o.condition == meas[c].condition &&
          (!best || std::fabs(o.angle - meas[c].angle) < std::fabs(best->angle - meas[c].angle)))
        best = &o;
    EXPECT_EQ(rows[c]["run"].get<int>(), best->run);
    EXPECT_EQ(rows[c]["simulated"].get<double>(), best->angle);
    EXPECT_EQ(rows[c]["measured"].get<double>(), meas[c].angle);
    EXPECT_EQ(rows[c]["params"]["mu"].get<double>(), best->params[0]);
  }
}

TEST_F(SyntheticAnswer, SurrogateQualityAndFactorialAnalysis) {
  const auto& s = (*answer)["surrogate"];
  EXPECT_EQ(s["points"].get<int>(), 125);
  EXPECT_LT(s["loo_rmse"].get<double>(), 0.5);  // deg; angles span about 10..50 deg
  const auto& f = (*answer)["factorial"];
  ASSERT_EQ(f.size(), 5u);  // one 5 x 5 factorial per speed
  for (const auto& entry : f) {
    EXPECT_EQ(entry["runs"].get<int>(), 25);
    EXPECT_EQ(entry["replicates"].get<int>(), 1);
    ASSERT_EQ(entry["main_effects"]["mu"].size(), 5u);
    // angle increases with sliding friction: main-effect means strictly increase
    for (std::size_t i = 1; i < 5; ++i)
      EXPECT_GT(entry["main_effects"]["mu"][i][1].get<double>(), entry["main_effects"]["mu"][i - 1][1].get<double>());
    ASSERT_EQ(entry["anova"].size(), 5u);
    EXPECT_EQ(entry["anova"][2]["source"], "Tukey non-additivity");
    EXPECT_EQ(entry["anova"][3]["dof"].get<int>(), 15);  // (5-1)(5-1) - 1
    EXPECT_LT(entry["anova"][0]["p"].get<double>(), 1e-6);  // sliding friction is highly significant
  }
}

TEST_F(SyntheticAnswer, MapsOfPredictionAndMisfitOverThePlane) {
  const auto& maps = (*answer)["maps"];
  ASSERT_TRUE(maps.is_object());
  const auto mu = maps["axes"]["mu"].get<std::vector<double>>();
  const auto mu_r = maps["axes"]["mu_r"].get<std::vector<double>>();
  ASSERT_EQ(mu.size(), 25u);
  ASSERT_EQ(mu_r.size(), 25u);
  EXPECT_DOUBLE_EQ(mu.front(), 0.0);
  EXPECT_DOUBLE_EQ(mu.back(), 1.0);
  ASSERT_EQ(maps["per_condition"].size(), drum_speeds.size());
  const std::size_t truth = 15 * 25 + 9;  // the node (0.625, 0.375), 0.005 from the true (0.62, 0.37)
  for (const auto& c : maps["per_condition"]) {
    const double rpm = c["condition"].get<double>();
    const auto pred = c["predicted"].get<std::vector<double>>();
    const auto z = c["misfit"].get<std::vector<double>>();
    ASSERT_EQ(pred.size(), 625u);
    ASSERT_EQ(z.size(), 625u);
    // at a design node (0, 0) the surrogate reproduces the formula within its 0.5 deg LOO bound,
    // far below the measurement there: z = (pred - meas) / sqrt(u^2 + var) is strongly negative
    EXPECT_NEAR(pred[0], synthetic_angle(0.0, 0.0, rpm), 0.5);
    EXPECT_LT(z[0], -10.0);
    // next to the truth the prediction agrees with the measurement within its 0.3 deg sigma
    EXPECT_LT(std::fabs(z[truth]), 1.0) << rpm;
    EXPECT_NEAR(pred[truth], c["measured"].get<double>(), 0.3) << rpm;
  }
}

TEST(Analyse, MapsOnlyForTwoParameters) {
  std::vector<Observation> obs;
  for (double mu : {0.0, 0.5, 1.0})
    for (double rpm : {10.0, 30.0}) obs.push_back({{mu}, rpm, synthetic_angle(mu, 0.3, rpm), 0.05, 1});
  AnswerOptions o;
  o.parameter_names = {"mu"};
  EXPECT_TRUE(analyse(obs, {{10, synthetic_angle(0.5, 0.3, 10), 0.3}}, o)["maps"].is_null());
}

TEST(Analyse, RejectsInconsistentInput) {
  const auto obs = factorial_campaign();
  auto meas = measurements();
  EXPECT_THROW(analyse({}, meas, options()), ParameterError);
  EXPECT_THROW(analyse(obs, {}, options()), ParameterError);
  AnswerOptions bad = options();
  bad.weights = {1.0, 2.0};
  EXPECT_THROW(analyse(obs, meas, bad), ParameterError);
  bad = options();
  bad.parameter_names = {"only_one"};
  EXPECT_THROW(analyse(obs, meas, bad), ParameterError);
  meas[2].uncertainty = 0;  // some but not all uncertainties
  EXPECT_THROW(analyse(obs, meas, options()), ParameterError);
  auto ragged = obs;
  ragged[3].params.push_back(1.0);
  EXPECT_THROW(analyse(ragged, measurements(), options()), ParameterError);
}

}  // namespace
}  // namespace grancal::calibration
