#include "grancal/campaign/expression.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "grancal/core/error.hpp"

namespace grancal::campaign {
namespace {

TEST(Expression, FollowsPrecedenceAndAssociativity) {
  const Expression e("1 + 2*3 - 4/2 ^ 2 - -1", {});
  // 1 + 6 - 4/4 + 1 = 7 (power binds tighter than division, unary minus on the last term)
  EXPECT_NEAR(e.evaluate({}), 7.0, 1e-12);
  EXPECT_NEAR(Expression("2^3^2", {}).evaluate({}), 512.0, 1e-9);  // right-associative: 2^(3^2)
}

TEST(Expression, EvaluatesVariablesAndFunctions) {
  const Expression e("20 + 15*tanh(2*mu) + max(rpm, 5)/10 + sqrt(abs(-4))", {"mu", "rpm"});
  const double expected = 20 + 15 * std::tanh(2 * 0.4) + 30.0 / 10 + 2.0;
  EXPECT_NEAR(e.evaluate({{"mu", 0.4}, {"rpm", 30.0}}), expected, 1e-12);
}

TEST(Expression, RefusesUnknownNamesAndBadSyntax) {
  EXPECT_THROW(Expression("1 + nope", {"mu"}), ParameterError);
  EXPECT_THROW(Expression("1 + (2", {}), ParameterError);
  EXPECT_THROW(Expression("frob(2)", {}), ParameterError);
  EXPECT_THROW(Expression("min(1)", {}), ParameterError);
  EXPECT_THROW(Expression("2 3", {}), ParameterError);
}

}  // namespace
}  // namespace grancal::campaign
