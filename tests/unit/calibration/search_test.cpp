#include "grancal/calibration/search.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "grancal/core/error.hpp"
#include "synthetic_drum.hpp"

namespace grancal::calibration {
namespace {

using testing::synthetic_objective;
using testing::true_mu;
using testing::true_mu_r;

TEST(SurrogateSearch, FindsKnownFrictionPairWithin30Evaluations) {
  SearchOptions o;  // defaults: 8 initial points, budget 30
  SurrogateSearch search({{0.0, 1.0}, {0.0, 1.0}}, o);
  while (!search.done()) {
    const std::vector<double> x = search.next();
    search.report(x, synthetic_objective(x[0], x[1]));
  }
  EXPECT_LE(search.evaluations(), 30);
  const std::vector<double> best = search.best_x();
  EXPECT_NEAR(best[0], true_mu, 0.02);
  EXPECT_NEAR(best[1], true_mu_r, 0.02);
  EXPECT_DOUBLE_EQ(search.best_objective(), synthetic_objective(best[0], best[1]));
}

TEST(SurrogateSearch, BatchOfPendingPointsSpreadsOutAndStillConverges) {
  SearchOptions o;
  o.seed = 5;
  SurrogateSearch search({{0.0, 1.0}, {0.0, 1.0}}, o);
  while (!search.done()) {
    // four parallel workers: ask for up to 4 points, then report them all
    std::vector<std::vector<double>> batch;
    while (static_cast<int>(batch.size()) < 4 && search.evaluations() + search.pending() < o.budget)
      batch.push_back(search.next());
    for (std::size_t i = 0; i < batch.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        EXPECT_GT(std::hypot(batch[i][0] - batch[j][0], batch[i][1] - batch[j][1]), 1e-3) << "duplicate in batch";
    for (const auto& x : batch) search.report(x, synthetic_objective(x[0], x[1]));
    EXPECT_EQ(search.pending(), 0);
  }
  EXPECT_LE(search.evaluations(), 30);
  // A batch sees fewer results per decision; the known optimum is still found to 0.03.
  EXPECT_NEAR(search.best_x()[0], true_mu, 0.03);
  EXPECT_NEAR(search.best_x()[1], true_mu_r, 0.03);
}

TEST(SurrogateSearch, StopsAfterPatienceWithoutImprovement) {
  SearchOptions o;
  o.initial_points = 4;
  o.patience = 3;
  SurrogateSearch search({{-1.0, 1.0}}, o);
  int n = 0;
  while (!search.done()) {
    search.report(search.next(), 5.0);  // a flat objective never improves
    ++n;
  }
  EXPECT_EQ(n, 4 + 3);
  EXPECT_EQ(search.best_objective(), 5.0);
  EXPECT_THROW(search.next(), Error);
}

TEST(SurrogateSearch, BudgetLimitsHandedOutPoints) {
  SearchOptions o;
  o.budget = 3;
  SurrogateSearch search({{0.0, 2.0}, {1.0, 3.0}}, o);
  for (int i = 0; i < 3; ++i) {
    const auto x = search.next();
    ASSERT_EQ(x.size(), 2u);
    EXPECT_GE(x[0], 0.0);
    EXPECT_LE(x[0], 2.0);
    EXPECT_GE(x[1], 1.0);
    EXPECT_LE(x[1], 3.0);
  }
  EXPECT_EQ(search.pending(), 3);
  EXPECT_THROW(search.next(), Error);
}

TEST(SurrogateSearch, RejectsBadInput) {
  EXPECT_THROW(SurrogateSearch({}, SearchOptions{}), ParameterError);
  EXPECT_THROW(SurrogateSearch({{1.0, 1.0}}, SearchOptions{}), ParameterError);
  SurrogateSearch s({{0.0, 1.0}}, SearchOptions{});
  EXPECT_THROW(s.report({2.0}, 1.0), ParameterError);
  EXPECT_THROW(s.report({0.5, 0.5}, 1.0), ParameterError);
  EXPECT_THROW(s.report({0.5}, NAN), ParameterError);
  EXPECT_TRUE(s.best_x().empty());
}

}  // namespace
}  // namespace grancal::calibration
