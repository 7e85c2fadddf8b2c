#include "grancal/calibration/anova.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::calibration {
namespace {

TEST(FDistribution, ClosedFormsForSmallDegreesOfFreedom) {
  for (double f : {0.01, 0.5, 1.0, 3.0, 20.0}) {
    // d1 = 2: P(F > f) = (1 + 2 f / d2)^(-d2/2)
    for (double d2 : {1.0, 5.0, 27.0}) EXPECT_NEAR(f_distribution_sf(f, 2, d2), std::pow(1 + 2 * f / d2, -d2 / 2), 1e-13);
    // d1 = d2 = 1: P(F > f) = 1 - (2/pi) atan(sqrt f)
    EXPECT_NEAR(f_distribution_sf(f, 1, 1), 1 - 2 / pi * std::atan(std::sqrt(f)), 1e-13);
  }
  EXPECT_EQ(f_distribution_sf(0, 3, 4), 1.0);
  EXPECT_EQ(f_distribution_sf(INFINITY, 3, 4), 0.0);
}

TEST(FDistribution, KnownQuantiles) {
  // Upper quantiles from standard F tables (and t_{0.975,10}^2 = 2.228139^2 for F(1,10)),
  // checked by numerical integration of the F density.
  EXPECT_NEAR(f_distribution_sf(4.964603, 1, 10), 0.05, 1e-6);
  EXPECT_NEAR(f_distribution_sf(3.325835, 5, 10), 0.05, 1e-6);
  EXPECT_NEAR(f_distribution_sf(4.938193, 3, 20), 0.01, 1e-6);
}

// Montgomery, Design and Analysis of Experiments, Example 5.1 (Table 5.1): battery life (h) for
// material type (A: 1, 2, 3) x temperature (B: 15, 70, 125 F), 4 replicates.
struct Battery {
  std::vector<double> material, temperature, life;
  Battery() {
    const double data[3][3][4] = {{{130, 155, 74, 180}, {34, 40, 80, 75}, {20, 70, 82, 58}},
                                  {{150, 188, 159, 126}, {136, 122, 106, 115}, {25, 70, 58, 45}},
                                  {{138, 110, 168, 160}, {174, 120, 150, 139}, {96, 104, 82, 60}}};
    const double temps[3] = {15, 70, 125};
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j)
        for (int k = 0; k < 4; ++k) {
          material.push_back(i + 1);
          temperature.push_back(temps[j]);
          life.push_back(data[i][j][k]);
        }
  }
};

TEST(TwoFactorAnova, MontgomeryBatteryLifeExample) {
  const Battery b;
  const AnovaTable t = two_factor_anova(b.material, b.temperature, b.life);
  ASSERT_EQ(t.rows.size(), 5u);
  // Montgomery Table 5.5: SS 10683.72, 39118.72, 9613.78, 18230.75, 77646.97; F 7.91, 28.97, 3.56;
  // P 0.0020, < 0.0001, 0.0186.
  EXPECT_NEAR(t.row("A").sum_squares, 10683.72, 0.01);
  EXPECT_NEAR(t.row("B").sum_squares, 39118.72, 0.01);
  EXPECT_NEAR(t.row("AB").sum_squares, 9613.78, 0.01);
  EXPECT_NEAR(t.row("Error").sum_squares, 18230.75, 0.01);
  EXPECT_NEAR(t.row("Total").sum_squares, 77646.97, 0.01);
  EXPECT_EQ(t.row("A").dof, 2);
  EXPECT_EQ(t.row("B").dof, 2);
  EXPECT_EQ(t.row("AB").dof, 4);
  EXPECT_EQ(t.row("Error").dof, 27);
  EXPECT_EQ(t.row("Total").dof, 35);
  EXPECT_NEAR(t.row("A").f, 7.91, 0.005);
  EXPECT_NEAR(t.row("B").f, 28.97, 0.005);
  EXPECT_NEAR(t.row("AB").f, 3.56, 0.005);
  EXPECT_NEAR(t.row("A").p, 0.0020, 0.00005);
  EXPECT_LT(t.row("B").p, 0.0001);
  EXPECT_NEAR(t.row("AB").p, 0.0186, 0.00005);
  EXPECT_TRUE(std::isnan(t.row("Error").f));
}

TEST(TwoFactorAnova, TukeyNonAdditivityWithOneObservationPerCell) {
  // Montgomery Example 5.2 (Table 5.10): impurity, temperature (100,125,150 F) x pressure
  // (25..45 psi), one observation per cell. Table 5.11: SS_N = 0.0985, SS_E = 1.9015 (7 dof),
  // F_N = 0.36; temperature 23.33, pressure 11.60, total 36.93.
  const double impurity[3][5] = {{5, 4, 6, 3, 5}, {3, 1, 4, 2, 3}, {1, 1, 3, 1, 2}};
  std::vector<double> temp, pressure, y;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 5; ++j) {
      temp.push_back(100 + 25 * i);
      pressure.push_back(25 + 5 * j);
      y.push_back(impurity[i][j]);
    }
  const AnovaTable t = two_factor_anova(temp, pressure, y);
  EXPECT_NEAR(t.row("A").sum_squares, 23.33, 0.005);
  EXPECT_NEAR(t.row("B").sum_squares, 11.60, 0.005);
  EXPECT_NEAR(t.row("Tukey non-additivity").sum_squares, 0.0985, 0.00005);
  EXPECT_NEAR(t.row("Error").sum_squares, 1.9015, 0.00005);
  EXPECT_EQ(t.row("Error").dof, 7);
  EXPECT_NEAR(t.row("Tukey non-additivity").f, 0.36, 0.005);
  EXPECT_NEAR(t.row("Total").sum_squares, 36.93, 0.005);
}

TEST(TwoFactorAnova, RejectsUnbalancedOrDegenerateDesigns) {
  EXPECT_THROW(two_factor_anova({1, 1, 2, 2, 2}, {1, 2, 1, 2, 2}, {1, 2, 3, 4, 5}), ParameterError);  // unbalanced
  EXPECT_THROW(two_factor_anova({1, 2, 1}, {1, 1, 2}, {1, 2, 3}), ParameterError);                    // empty cell
  EXPECT_THROW(two_factor_anova({1, 1}, {1, 2}, {1, 2}), ParameterError);                             // one A level
  EXPECT_THROW(two_factor_anova({1, 2}, {1, 2}, {1}), ParameterError);                                // lengths
}

TEST(MainEffect, BatteryMaterialMeans) {
  // Montgomery Example 5.1 totals per material: 998, 1300, 1501 over 12 runs each.
  const Battery b;
  const auto e = main_effect(b.material, b.life);
  ASSERT_EQ(e.size(), 3u);
  EXPECT_EQ(e[0].first, 1.0);
  EXPECT_NEAR(e[0].second, 998.0 / 12, 1e-12);
  EXPECT_NEAR(e[1].second, 1300.0 / 12, 1e-12);
  EXPECT_NEAR(e[2].second, 1501.0 / 12, 1e-12);
}

}  // namespace
}  // namespace grancal::calibration
