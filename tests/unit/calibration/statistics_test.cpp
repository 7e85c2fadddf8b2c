#include "grancal/calibration/statistics.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace grancal::calibration {
namespace {

TEST(IncompleteBeta, ClosedForms) {
  for (double x : {0.0, 0.1, 0.37, 0.5, 0.9, 1.0}) {
    EXPECT_NEAR(regularized_incomplete_beta(x, 1, 1), x, 1e-14);                        // uniform
    EXPECT_NEAR(regularized_incomplete_beta(x, 3, 1), std::pow(x, 3), 1e-14);           // I_x(a,1) = x^a
    EXPECT_NEAR(regularized_incomplete_beta(x, 1, 2.5), 1 - std::pow(1 - x, 2.5), 1e-14);  // I_x(1,b)
    // symmetry I_x(a,b) = 1 - I_{1-x}(b,a)
    EXPECT_NEAR(regularized_incomplete_beta(x, 2.3, 7.1), 1 - regularized_incomplete_beta(1 - x, 7.1, 2.3), 1e-13);
  }
  EXPECT_NEAR(regularized_incomplete_beta(0.5, 13.5, 13.5), 0.5, 1e-14);
  EXPECT_TRUE(std::isnan(regularized_incomplete_beta(1.5, 1, 1)));
}

TEST(NormalDistribution, KnownValues) {
  EXPECT_NEAR(normal_cdf(0.0), 0.5, 1e-15);
  EXPECT_NEAR(normal_cdf(1.959963984540054), 0.975, 1e-12);  // the two-sided 95% quantile
  EXPECT_NEAR(normal_cdf(-1.0) + normal_cdf(1.0), 1.0, 1e-15);
  EXPECT_NEAR(normal_pdf(0.0), 1.0 / std::sqrt(2.0 * 3.14159265358979323846), 1e-15);
  EXPECT_NEAR(normal_pdf(1.0), 0.24197072451914337, 1e-15);  // exp(-1/2) / sqrt(2 pi)
}

}  // namespace
}  // namespace grancal::calibration
