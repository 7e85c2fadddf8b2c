#include "grancal/calibration/posterior.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "grancal/core/error.hpp"
#include "slipping_drum.hpp"

namespace grancal::calibration {
namespace {

// A linear response y = a + b x1 at one condition, fitted exactly (dense noise-free runs):
// the posterior over x1 for one measurement m +- u is then the normal N((m - a)/b, (u/b)^2)
// truncated to the box, so its 68 / 95 % intervals and its credibility are closed-form.
struct LinearCase {
  RegimeSurrogate surrogate;
  std::vector<SimulatedValue> runs;
  LinearCase() {
    int run = 0;
    for (int i = 0; i <= 10; ++i)
      for (int j = 0; j <= 4; ++j) {
        SimulatedValue v;
        v.params = {i / 10.0, j / 4.0};
        v.condition = 30;
        v.value = 20.0 + 10.0 * v.params[0];  // x2 does not matter
        v.standard_error = 1e-4;
        v.run = ++run;
        runs.push_back(v);
      }
    surrogate.fit(runs, 1);
  }
};

PosteriorOptions box_options(int grid = 81) {
  PosteriorOptions o;
  o.names = {"x1", "x2"};
  o.bounds = {{0.0, 1.0}, {0.0, 1.0}};
  o.grid = grid;
  o.samples = 2000;
  return o;
}

TEST(Posterior, LinearResponseGivesTheNormalPosterior) {
  LinearCase c;
  // m = 25 +- 0.5 deg: x1 ~ N(0.5, 0.05^2), x2 uniform
  const Posterior post(c.surrogate, {{30, 0, 25.0, 0.5, 1.0}}, box_options());
  EXPECT_NEAR(post.map()[0], 0.5, 0.01);
  const Marginal m1 = post.marginal(0);
  EXPECT_NEAR(m1.mean, 0.5, 0.005);
  EXPECT_NEAR(m1.sd, 0.05, 0.005);
  // HPD intervals of a normal: +-1 sd (68 %), +-1.96 sd (95 %), to within one grid cell (0.0125)
  EXPECT_NEAR(m1.hpd68.first, 0.45, 0.0125);
  EXPECT_NEAR(m1.hpd68.second, 0.55, 0.0125);
  EXPECT_NEAR(m1.hpd95.first, 0.402, 0.0125);
  EXPECT_NEAR(m1.hpd95.second, 0.598, 0.0125);
  const Marginal m2 = post.marginal(1);
  EXPECT_NEAR(m2.mean, 0.5, 0.01);  // uniform over [0, 1]
  EXPECT_NEAR(m2.sd, 1.0 / std::sqrt(12.0), 0.01);
  EXPECT_NEAR(post.correlation()(0, 1), 0.0, 0.02);
  // credibility of x1 = 0.5 + k sd is the normal's central mass P(|z| < k) (x2 any)
  EXPECT_NEAR(post.credibility({0.55, 0.3}), 0.6827, 0.03);
  EXPECT_NEAR(post.credibility({0.4, 0.9}), 0.9545, 0.02);
  // on the mode's own grid row: at most that row's mass, 0.0125 / (0.05 sqrt(2 pi)) = 0.0997
  EXPECT_LT(post.credibility({0.5, 0.1}), 0.105);
  EXPECT_GT(post.credibility({0.1, 0.5}), 0.999);
  EXPECT_DOUBLE_EQ(post.credibility({1.2, 0.5}), 1.0);  // outside the box
  // samples follow the posterior: mean and sd of x1
  double s = 0, s2 = 0;
  const auto draws = post.samples(2000, 3);
  for (const auto& x : draws) s += x[0], s2 += x[0] * x[0];
  const double mean = s / 2000.0;
  EXPECT_NEAR(mean, 0.5, 0.005);
  EXPECT_NEAR(std::sqrt(s2 / 2000.0 - mean * mean), 0.05, 0.005);
}

TEST(Posterior, CredibilityFromTheWrittenGridMatches) {
  LinearCase c;
  const Posterior post(c.surrogate, {{30, 0, 25.0, 0.5, 1.0}}, box_options(41));
  const nlohmann::json j = post.to_json({"angle"});
  for (const std::vector<double>& x : std::vector<std::vector<double>>{{0.5, 0.5}, {0.55, 0.2}, {0.42, 0.77}, {0.2, 0.5}})
    EXPECT_NEAR(credibility_from_grid(j["grid"], x), post.credibility(x), 0.02) << x[0] << ", " << x[1];
  EXPECT_THROW(credibility_from_grid(j["grid"], {1.5, 0.5}), ParameterError);
  EXPECT_THROW(credibility_from_grid(j["grid"], {0.5}), ParameterError);
  EXPECT_EQ(j["region_95"]["contains_map"], true);
  EXPECT_EQ(j["prior"]["x1"]["kind"], "uniform");
}

// The posterior-sample curves in the JSON: each of the first draws' predicted angle over the
// measured speeds. On a response linear in x1 and the speed, y = 20 + 10 x1 + 0.1 (rpm - 30),
// fitted from dense noise-free runs, each curve is that line at the draw's x1 (the surrogate
// reproduces the plane to well under 0.05 deg inside the runs' hull).
TEST(Posterior, SampleCurvesFollowTheDraws) {
  std::vector<SimulatedValue> runs;
  int run = 0;
  for (int i = 0; i <= 10; ++i)
    for (int j = 0; j <= 2; ++j)
      for (double rpm : {10.0, 30.0, 50.0}) {
        SimulatedValue v;
        v.params = {i / 10.0, j / 2.0};
        v.condition = rpm;
        v.value = 20.0 + 10.0 * v.params[0] + 0.1 * (rpm - 30.0);
        v.standard_error = 1e-4;
        v.run = ++run;
        runs.push_back(v);
      }
  RegimeSurrogate surrogate;
  surrogate.fit(runs, 1);
  const Posterior post(surrogate, {{10, 0, 23.0, 0.5, 1.0}, {50, 0, 27.0, 0.5, 1.0}}, box_options(41));
  const nlohmann::json j = post.to_json({"angle"});
  const nlohmann::json& curves = j["samples"]["predicted"];
  ASSERT_EQ(curves.size(), 20u);
  EXPECT_EQ(j["samples"]["predicted_observable"], "angle");
  for (std::size_t s = 0; s < curves.size(); ++s) {
    const double x1 = j["samples"]["points"][s][0].get<double>();
    ASSERT_EQ(curves[s].size(), 25u);  // 25 even steps over [10, 50] hold both measured speeds
    EXPECT_DOUBLE_EQ(curves[s].front()["condition"].get<double>(), 10.0);
    EXPECT_DOUBLE_EQ(curves[s].back()["condition"].get<double>(), 50.0);
    for (const nlohmann::json& p : curves[s]) {
      const double rpm = p["condition"].get<double>();
      EXPECT_NEAR(p["predicted"].get<double>(), 20.0 + 10.0 * x1 + 0.1 * (rpm - 30.0), 0.05) << "draw " << s << " at " << rpm;
    }
  }
}

// Two measurements of one linear response: the weight scales a measurement's precision, so
// weight 4 on u = 1 equals u = 0.5 (same posterior sd).
TEST(Posterior, WeightScalesTheMeasurementPrecision) {
  LinearCase c;
  const Posterior a(c.surrogate, {{30, 0, 25.0, 1.0, 4.0}}, box_options());
  const Posterior b(c.surrogate, {{30, 0, 25.0, 0.5, 1.0}}, box_options());
  EXPECT_NEAR(a.marginal(0).sd, b.marginal(0).sd, 1e-6);
}

TEST(Posterior, RefusesBadMeasurements) {
  LinearCase c;
  EXPECT_THROW(Posterior(c.surrogate, {}, box_options()), ParameterError);
  EXPECT_THROW(Posterior(c.surrogate, {{30, 1, 25.0, 0.5, 1.0}}, box_options()), ParameterError);  // no such observable
  EXPECT_THROW(Posterior(c.surrogate, {{30, 0, 25.0, 0.0, 1.0}}, box_options()), ParameterError);  // u = 0
  PosteriorOptions o = box_options();
  o.bounds.pop_back();
  EXPECT_THROW(Posterior(c.surrogate, {{30, 0, 25.0, 0.5, 1.0}}, o), ParameterError);
}

}  // namespace
}  // namespace grancal::calibration
