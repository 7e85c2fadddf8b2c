#include "grancal/calibration/gaussian_process.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "grancal/calibration/design.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/random.hpp"

namespace grancal::calibration {
namespace {

double smooth(double x, double y) { return std::sin(3 * x) + std::cos(2 * y); }  // range about [-1.4, 2]

struct Data {
  Eigen::MatrixXd X;
  Eigen::VectorXd y;
};

Data grid_data(int per_axis) {
  Data d{Eigen::MatrixXd(per_axis * per_axis, 2), Eigen::VectorXd(per_axis * per_axis)};
  for (int i = 0; i < per_axis; ++i)
    for (int j = 0; j < per_axis; ++j) {
      const int r = i * per_axis + j;
      d.X(r, 0) = i / (per_axis - 1.0);
      d.X(r, 1) = j / (per_axis - 1.0);
      d.y(r) = smooth(d.X(r, 0), d.X(r, 1));
    }
  return d;
}

Data lhs_data(int n, std::uint64_t seed) {
  const auto design = latin_hypercube({{"x", {}, 0, 1}, {"y", {}, 0, 1}}, n, seed);
  Data d{Eigen::MatrixXd(n, 2), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) {
    d.X(i, 0) = design[static_cast<std::size_t>(i)].values[0];
    d.X(i, 1) = design[static_cast<std::size_t>(i)].values[1];
    d.y(i) = smooth(d.X(i, 0), d.X(i, 1));
  }
  return d;
}

double test_rmse(const GaussianProcess& gp, double (*f)(double, double)) {
  Random rng(99);
  double sum = 0;
  const int m = 200;
  for (int i = 0; i < m; ++i) {
    const Eigen::Vector2d x(rng.uniform(), rng.uniform());
    const double e = gp.predict(x).mean - f(x(0), x(1));
    sum += e * e;
  }
  return std::sqrt(sum / m);
}

TEST(GaussianProcess, InterpolatesNoiseFreeTrainingPoints) {
  for (GpKernel kernel : {GpKernel::matern52, GpKernel::squared_exponential}) {
    const Data d = grid_data(5);  // 25 points on a 5 x 5 grid, as the thesis design
    GpOptions o;
    o.kernel = kernel;
    GaussianProcess gp(o);
    gp.fit(d.X, d.y, Eigen::VectorXd::Zero(d.y.size()));
    for (Eigen::Index i = 0; i < d.y.size(); ++i) {
      const GpPrediction p = gp.predict(d.X.row(i).transpose());
      EXPECT_NEAR(p.mean, d.y(i), 1e-4);  // only the 1e-8 jitter separates it from exact
      EXPECT_LT(p.variance, 1e-6 * gp.hyperparameters().signal_variance);
    }
  }
}

TEST(GaussianProcess, PredictsSmooth2DFunctionBetweenPoints) {
  const Data d = lhs_data(30, 3);
  GaussianProcess gp;
  gp.fit(d.X, d.y, Eigen::VectorXd::Zero(30));
  // 30 space-filling points for sin(3x) + cos(2y) on the unit square: RMSE at 200 random
  // points well under 1% of the function's range of about 3.4.
  EXPECT_LT(test_rmse(gp, smooth), 0.02);
}

TEST(GaussianProcess, VarianceSmallAtDataLargeFarAway) {
  const Data d = grid_data(5);
  GaussianProcess gp;
  gp.fit(d.X, d.y, Eigen::VectorXd::Zero(25));
  const double prior = gp.hyperparameters().signal_variance;
  const double at_data = gp.predict(Eigen::Vector2d(0.5, 0.5)).variance;
  const double between = gp.predict(Eigen::Vector2d(0.125, 0.375)).variance;
  const GpPrediction far = gp.predict(Eigen::Vector2d(30.0, -30.0));
  EXPECT_LT(at_data, 1e-6 * prior);
  EXPECT_GT(between, at_data);
  EXPECT_LT(between, 0.05 * prior);
  // Far from all data the posterior returns to the prior: variance -> k(x,x), mean -> data mean.
  EXPECT_NEAR(far.variance, prior, 1e-6 * prior);
  EXPECT_NEAR(far.mean, d.y.mean(), 1e-6);
}

TEST(GaussianProcess, GivenNoiseSmoothsInsteadOfInterpolating) {
  const Data clean = lhs_data(40, 5);
  Random rng(17);
  const double sigma = 0.1;
  Eigen::VectorXd noisy = clean.y;
  for (Eigen::Index i = 0; i < noisy.size(); ++i) noisy(i) += sigma * rng.normal();

  GaussianProcess with_noise, without_noise;
  with_noise.fit(clean.X, noisy, Eigen::VectorXd::Constant(40, sigma * sigma));
  without_noise.fit(clean.X, noisy, Eigen::VectorXd::Zero(40));
  // Told the noise, the GP does not pass through the noisy targets: its residuals at the data
  // are of the order of sigma, and it tracks the true function better than the data do.
  double resid2 = 0;
  for (Eigen::Index i = 0; i < 40; ++i) resid2 += std::pow(with_noise.predict_mean(clean.X.row(i).transpose()) - noisy(i), 2);
  EXPECT_GT(std::sqrt(resid2 / 40), 0.3 * sigma);
  EXPECT_LT(test_rmse(with_noise, smooth), 0.7 * sigma);
  EXPECT_LT(test_rmse(with_noise, smooth), test_rmse(without_noise, smooth));
}

TEST(GaussianProcess, LearnsUnknownNoiseLevel) {
  const Data clean = lhs_data(60, 8);
  Random rng(23);
  const double sigma = 0.1;
  Eigen::VectorXd noisy = clean.y;
  for (Eigen::Index i = 0; i < noisy.size(); ++i) noisy(i) += sigma * rng.normal();
  GpOptions o;
  o.learn_noise = true;
  GaussianProcess gp(o);
  gp.fit(clean.X, noisy, Eigen::VectorXd::Zero(60));
  const double learned = std::sqrt(gp.hyperparameters().noise_variance);
  EXPECT_GT(learned, 0.5 * sigma);  // maximum-likelihood estimate from 60 points: within a factor 2
  EXPECT_LT(learned, 2.0 * sigma);
  EXPECT_LT(test_rmse(gp, smooth), 0.7 * sigma);
}

TEST(GaussianProcess, ClosedFormLeaveOneOutMatchesBruteForce) {
  // R&W eq. 5.12 against the direct formula with point i left out (same kernel, same prior
  // mean ybar): mu_i = ybar + k_i^T (K_-i + s^2 I)^-1 (y_-i - ybar),
  // var_i = k(x_i, x_i) - k_i^T (K_-i + s^2 I)^-1 k_i + s^2.
  const Data d = lhs_data(12, 2);
  GaussianProcess gp;
  gp.fit(d.X, d.y, Eigen::VectorXd::Constant(12, 1e-3));
  // the given noise plus the jitter the GP adds to every diagonal entry
  const double s2 = 1e-3 + gp_jitter * gp.covariance(d.X.row(0).transpose(), d.X.row(0).transpose());
  const std::vector<GpPrediction> loo = gp.leave_one_out();
  for (Eigen::Index i = 0; i < 12; ++i) {
    Eigen::MatrixXd K(11, 11);
    Eigen::VectorXd k(11), y(11);
    std::vector<Eigen::Index> rest;
    for (Eigen::Index j = 0; j < 12; ++j)
      if (j != i) rest.push_back(j);
    for (std::size_t a = 0; a < 11; ++a) {
      const Eigen::VectorXd xa = d.X.row(rest[a]).transpose();
      k(static_cast<Eigen::Index>(a)) = gp.covariance(xa, d.X.row(i).transpose());
      y(static_cast<Eigen::Index>(a)) = d.y(rest[a]) - gp.prior_mean();
      for (std::size_t b = 0; b < 11; ++b)
        K(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b)) = gp.covariance(xa, d.X.row(rest[b]).transpose());
    }
    K.diagonal().array() += s2;
    const Eigen::LLT<Eigen::MatrixXd> llt(K);
    const double mean = gp.prior_mean() + k.dot(llt.solve(y));
    const Eigen::VectorXd xi = d.X.row(i).transpose();
    const double var = gp.covariance(xi, xi) - k.dot(llt.solve(k)) + s2;
    EXPECT_NEAR(loo[static_cast<std::size_t>(i)].mean, mean, 1e-9);
    EXPECT_NEAR(loo[static_cast<std::size_t>(i)].variance, var, 1e-9);
  }
}

TEST(GaussianProcess, RejectsBadInput) {
  GaussianProcess gp;
  EXPECT_THROW(gp.predict(Eigen::Vector2d(0, 0)), Error);
  const Data d = grid_data(3);
  EXPECT_THROW(gp.fit(d.X, d.y.head(4), Eigen::VectorXd::Zero(9)), ParameterError);
  EXPECT_THROW(gp.fit(d.X, d.y, Eigen::VectorXd::Constant(9, -1.0)), ParameterError);
  Eigen::VectorXd bad = d.y;
  bad(2) = NAN;
  EXPECT_THROW(gp.fit(d.X, bad, Eigen::VectorXd::Zero(9)), ParameterError);
  gp.fit(d.X, d.y, Eigen::VectorXd::Zero(9));
  EXPECT_THROW(gp.predict(Eigen::Vector3d(0, 0, 0)), ParameterError);
}

}  // namespace
}  // namespace grancal::calibration
