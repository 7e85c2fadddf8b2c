// Type-pair constants (PHYSICS.md "Effective properties").
#include <gtest/gtest.h>

#include <cmath>

#include "grancal/core/constants.hpp"
#include "grancal/model/pair_table.hpp"

using namespace grancal;

namespace {
const Material steel{"steel", 7800.0, 2.0e11, 0.3, false};
const Material rubber{"rubber", 1100.0, 1.0e7, 0.45, false};
}  // namespace

// 1/Y* = (1-nu_i^2)/Y_i + (1-nu_j^2)/Y_j ;  1/G* = 2(2-nu_i)(1+nu_i)/Y_i + 2(2-nu_j)(1+nu_j)/Y_j
TEST(PairTable, EffectivePropertiesOfUnlikeMaterials) {
  const PairConstants c = make_pair_constants(steel, rubber, {0.5, 0.4, 0.1});
  const double y_star = 1.0 / ((1.0 - 0.09) / 2.0e11 + (1.0 - 0.2025) / 1.0e7);
  const double g_star = 1.0 / (2.0 * 1.7 * 1.3 / 2.0e11 + 2.0 * 1.55 * 1.45 / 1.0e7);
  EXPECT_NEAR(c.y_star, y_star, 1e-12 * y_star);
  EXPECT_NEAR(c.g_star, g_star, 1e-12 * g_star);
  EXPECT_DOUBLE_EQ(c.mu, 0.4);
  EXPECT_DOUBLE_EQ(c.mu_r, 0.1);
  // symmetric in the two materials
  const PairConstants d = make_pair_constants(rubber, steel, {0.5, 0.4, 0.1});
  EXPECT_DOUBLE_EQ(d.y_star, c.y_star);
  EXPECT_DOUBLE_EQ(d.g_star, c.g_star);
}

// Like materials: Y* = Y / (2 (1 - nu^2)), G* = Y / (4 (2 - nu)(1 + nu)).
TEST(PairTable, EffectivePropertiesOfLikeMaterials) {
  const PairConstants c = make_pair_constants(steel, steel, {0.5, 0.4, 0.1});
  EXPECT_NEAR(c.y_star, 2.0e11 / (2.0 * 0.91), 1e-3);
  EXPECT_NEAR(c.g_star, 2.0e11 / (4.0 * 1.7 * 1.3), 1e-3);
}

// beta = ln(e) / sqrt(ln(e)^2 + pi^2), NOT the thesis's eq. 14 ln(e)/sqrt(ln(e)^2) = -1.
TEST(PairTable, BetaIncludesPiSquaredErratum) {
  for (double e : {0.16, 0.5, 0.9}) {
    const PairConstants c = make_pair_constants(steel, steel, {e, 0.4, 0.1});
    const double expected = std::log(e) / std::sqrt(std::log(e) * std::log(e) + pi * pi);
    EXPECT_NEAR(c.beta, expected, 1e-15) << "e = " << e;
    EXPECT_GT(c.beta, -1.0 + 1e-3) << "the thesis's formula without pi^2 gives -1 for every e < 1";
    EXPECT_LT(c.beta, 0.0);
  }
  EXPECT_NEAR(make_pair_constants(steel, steel, {0.16, 0.4, 0.1}).beta, -0.503868, 1e-6);  // ln 0.16 = -1.83258
  EXPECT_EQ(make_pair_constants(steel, steel, {1.0, 0.4, 0.1}).beta, 0.0);  // elastic: no damping
}

// gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*), S_n = 2 Y* sqrt(R* delta): damp_n = -2 sqrt(5/6) beta sqrt(2 Y*);
// gamma_t likewise with S_t = 8 G* sqrt(R* delta): damp_t = -2 sqrt(5/6) beta sqrt(8 G*).
TEST(PairTable, DampingPrefactors) {
  const PairConstants c = make_pair_constants(steel, rubber, {0.3, 0.4, 0.1});
  const double k = -2.0 * std::sqrt(5.0 / 6.0) * c.beta;
  EXPECT_NEAR(c.damp_n, k * std::sqrt(2.0 * c.y_star), 1e-12 * c.damp_n);
  EXPECT_NEAR(c.damp_t, k * std::sqrt(8.0 * c.g_star), 1e-12 * c.damp_t);
  EXPECT_GT(c.damp_n, 0.0);
  // the prefactor reproduces gamma_n for a contact: R* = 1 mm, delta = 1 um, m* = 1 g
  const double r = 1e-3, delta = 1e-6, m = 1e-3;
  const double gamma_n = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(2.0 * c.y_star * std::sqrt(r * delta) * m);
  EXPECT_NEAR(c.damp_n * std::sqrt(m * std::sqrt(r * delta)), gamma_n, 1e-12 * gamma_n);
}

TEST(PairTable, TableIsSymmetric) {
  PairTable t(3);
  const PairConstants c = make_pair_constants(steel, rubber, {0.3, 0.4, 0.1});
  t.set(0, 2, c);
  EXPECT_EQ(t.types(), 3);
  EXPECT_DOUBLE_EQ(t(2, 0).y_star, c.y_star);
  EXPECT_DOUBLE_EQ(t(0, 2).mu, 0.4);
  EXPECT_EQ(t(1, 1).y_star, 0.0);  // unset
}
