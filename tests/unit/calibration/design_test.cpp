#include "grancal/calibration/design.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "grancal/core/error.hpp"

namespace grancal::calibration {
namespace {

const std::vector<double> thesis_levels = {0.0, 0.25, 0.5, 0.75, 1.0};

// Thesis Table 4 ("Simulation planning"), runs 1..25: (rolling, static).
const double table4[25][2] = {{0, 0},       {0, 0.25},    {0, 0.5},    {0, 0.75},    {0, 1.0},
                              {0.25, 0},    {0.25, 0.25}, {0.25, 0.5}, {0.25, 0.75}, {0.25, 1.0},
                              {0.5, 0},     {0.5, 0.25},  {0.5, 0.5},  {0.5, 0.75},  {0.5, 1.0},
                              {0.75, 0},    {0.75, 0.25}, {0.75, 0.5}, {0.75, 0.75}, {0.75, 1.0},
                              {1.0, 0},     {1.0, 0.25},  {1.0, 0.5},  {1.0, 0.75},  {1.0, 1.0}};

TEST(FullFactorial, ReproducesThesisTable4Exactly) {
  const std::vector<Factor> factors = {{"rolling", thesis_levels}, {"static", thesis_levels}};
  const std::vector<DesignPoint> design = full_factorial(factors);
  ASSERT_EQ(design.size(), 25u);
  for (std::size_t i = 0; i < design.size(); ++i) {
    EXPECT_EQ(design[i].run, static_cast<int>(i) + 1);
    ASSERT_EQ(design[i].values.size(), 2u);
    EXPECT_EQ(design[i].values[0], table4[i][0]) << "run " << i + 1;  // exact: levels are copied
    EXPECT_EQ(design[i].values[1], table4[i][1]) << "run " << i + 1;
  }
  // Table 7 cites runs 23 and 24 as (rolling 1.0, static 0.5) and (1.0, 0.75).
  EXPECT_EQ(design[22].values, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(design[23].values, (std::vector<double>{1.0, 0.75}));
}

TEST(FullFactorial, FirstFactorSlowestForMixedLevelCounts) {
  const std::vector<Factor> factors = {{"a", {1, 2}}, {"b", {10, 20, 30}}, {"c", {-1, 1}}};
  const std::vector<DesignPoint> d = full_factorial(factors);
  ASSERT_EQ(d.size(), 12u);
  EXPECT_EQ(d[0].values, (std::vector<double>{1, 10, -1}));
  EXPECT_EQ(d[1].values, (std::vector<double>{1, 10, 1}));
  EXPECT_EQ(d[2].values, (std::vector<double>{1, 20, -1}));
  EXPECT_EQ(d[6].values, (std::vector<double>{2, 10, -1}));
  EXPECT_EQ(d[11].values, (std::vector<double>{2, 30, 1}));
  EXPECT_EQ(d[11].run, 12);
}

TEST(FullFactorial, RejectsEmptyInput) {
  EXPECT_THROW(full_factorial({}), ParameterError);
  EXPECT_THROW(full_factorial({{"a", {}}}), ParameterError);
}

TEST(LatinHypercube, EveryStratumOfEveryFactorHoldsExactlyOnePoint) {
  const std::vector<Factor> factors = {{"mu", {}, 0.1, 0.9}, {"mu_r", {}, 0.0, 0.5}, {"rpm", {}, 10, 50}};
  const int n = 17;
  const std::vector<DesignPoint> d = latin_hypercube(factors, n, 42);
  ASSERT_EQ(d.size(), static_cast<std::size_t>(n));
  for (std::size_t k = 0; k < factors.size(); ++k) {
    std::vector<int> hits(n, 0);
    for (const DesignPoint& p : d) {
      const double u = (p.values[k] - factors[k].lo) / (factors[k].hi - factors[k].lo);
      ASSERT_GE(u, 0.0);
      ASSERT_LT(u, 1.0);
      ++hits[static_cast<std::size_t>(std::floor(u * n))];  // stratum index floor(u n)
    }
    EXPECT_TRUE(std::all_of(hits.begin(), hits.end(), [](int h) { return h == 1; })) << "factor " << k;
  }
  for (int i = 0; i < n; ++i) EXPECT_EQ(d[static_cast<std::size_t>(i)].run, i + 1);
}

TEST(LatinHypercube, SeededAndReproducible) {
  const std::vector<Factor> f = {{"x", {}, 0, 1}, {"y", {}, 0, 1}};
  const auto a = latin_hypercube(f, 8, 7), b = latin_hypercube(f, 8, 7), c = latin_hypercube(f, 8, 8);
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].values, b[i].values);
  bool differs = false;
  for (std::size_t i = 0; i < a.size(); ++i) differs = differs || a[i].values != c[i].values;
  EXPECT_TRUE(differs);
}

TEST(LatinHypercube, MaximinSpreadsPoints) {
  // 10 points in the unit square: a maximin choice keeps every pair apart. The best possible
  // LHS spacing is about 0.3; a single random LHS often has a pair closer than 0.05.
  const std::vector<Factor> f = {{"x", {}, 0, 1}, {"y", {}, 0, 1}};
  for (std::uint64_t seed = 1; seed <= 5; ++seed) EXPECT_GT(min_pairwise_distance(latin_hypercube(f, 10, seed), f), 0.1);
}

TEST(LatinHypercube, MinPairwiseDistanceByHand) {
  const std::vector<Factor> f = {{"x", {}, 0, 2}, {"y", {}, 0, 1}};
  // Unit-cube coordinates (0,0), (0.5,0.5), (1,0): closest pair at sqrt(0.5).
  const std::vector<DesignPoint> p = {{1, {0, 0}}, {2, {1, 0.5}}, {3, {2, 0}}};
  EXPECT_NEAR(min_pairwise_distance(p, f), std::sqrt(0.5), 1e-15);
}

TEST(LatinHypercube, RejectsBadInput) {
  EXPECT_THROW(latin_hypercube({{"x", {}, 1, 1}}, 4, 1), ParameterError);
  EXPECT_THROW(latin_hypercube({{"x", {}, 0, 1}}, 0, 1), ParameterError);
  EXPECT_THROW(latin_hypercube({}, 4, 1), ParameterError);
}

}  // namespace
}  // namespace grancal::calibration
