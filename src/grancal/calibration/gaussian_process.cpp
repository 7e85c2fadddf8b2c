#include "grancal/calibration/gaussian_process.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/random.hpp"

namespace grancal::calibration {
namespace {

// Bounds of the hyperparameters in the scaled space (inputs in [0,1], targets of unit variance).
constexpr double min_length = 0.01, max_length = 20.0;
constexpr double min_signal = 1e-2, max_signal = 1e2;
constexpr double min_noise = 1e-8, max_noise = 1.0;
constexpr double failed_likelihood = -1e12;

// k(r) for r^2 = sum_k (dx_k / l_k)^2. Matern 5/2: R&W eq. 4.17; squared exponential: eq. 4.9.
double kernel_value(GpKernel kernel, double signal, double r2) {
  if (kernel == GpKernel::squared_exponential) return signal * std::exp(-0.5 * r2);
  const double s5r = std::sqrt(5.0 * r2);
  return signal * (1.0 + s5r + 5.0 * r2 / 3.0) * std::exp(-s5r);
}

void require_finite(const char* what, const Eigen::MatrixXd& m) {
  if (!m.allFinite()) throw ParameterError(what, "contains a non-finite value");
}

}  // namespace

void GaussianProcess::standardise(const Eigen::MatrixXd& X, const Eigen::VectorXd& y,
                                  const Eigen::VectorXd& noise_variance) {
  if (X.rows() < 1 || X.cols() < 1) throw ParameterError("GP inputs", "need at least one point of dimension >= 1");
  if (y.size() != X.rows() || noise_variance.size() != X.rows())
    throw ParameterError("GP data", "X, y and noise_variance must have the same number of points");
  require_finite("GP inputs", X);
  require_finite("GP targets", y);
  require_finite("GP noise variance", noise_variance);
  if (noise_variance.minCoeff() < 0) throw ParameterError("GP noise variance", "must be >= 0");

  const Eigen::Index n = X.rows(), d = X.cols();
  x_offset_ = X.colwise().minCoeff().transpose();
  x_scale_ = X.colwise().maxCoeff().transpose() - x_offset_;
  for (Eigen::Index k = 0; k < d; ++k)
    if (!(x_scale_(k) > 0)) x_scale_(k) = 1.0;  // a constant input: any scale will do
  x_.resize(n, d);
  for (Eigen::Index i = 0; i < n; ++i) x_.row(i) = scaled(X.row(i).transpose()).transpose();

  y_mean_ = y.mean();
  const double var = n > 1 ? (y.array() - y_mean_).square().sum() / static_cast<double>(n - 1) : 0.0;
  y_scale_ = var > 0 ? std::sqrt(var) : 1.0;
  y_ = (y.array() - y_mean_) / y_scale_;
  noise_ = noise_variance / (y_scale_ * y_scale_);

  sq_diff_.assign(static_cast<std::size_t>(d), Eigen::MatrixXd(n, n));
  for (Eigen::Index k = 0; k < d; ++k)
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i) {
        const double dx = x_(i, k) - x_(j, k);
        sq_diff_[static_cast<std::size_t>(k)](i, j) = dx * dx;
      }
}

Eigen::VectorXd GaussianProcess::scaled(const Eigen::VectorXd& x) const {
  return (x - x_offset_).cwiseQuotient(x_scale_);
}

double GaussianProcess::evaluate(const Eigen::VectorXd& theta, bool keep) {
  const Eigen::Index n = x_.rows(), d = x_.cols();
  const double signal = std::exp(theta(d));
  const double learned_noise = options_.learn_noise ? std::exp(theta(d + 1)) : 0.0;
  // The covariance is built in a reused workspace and factorised in place (no allocation per
  // likelihood evaluation once the sizes are set).
  Eigen::MatrixXd& K = workspace_;
  K.setZero(n, n);
  for (Eigen::Index k = 0; k < d; ++k) K.noalias() += sq_diff_[static_cast<std::size_t>(k)] * std::exp(-2.0 * theta(k));
  for (Eigen::Index j = 0; j < n; ++j)
    for (Eigen::Index i = 0; i < n; ++i) K(i, j) = kernel_value(options_.kernel, signal, K(i, j));
  K.diagonal().array() += noise_.array() + learned_noise + gp_jitter * signal;

  factor_.compute(K);
  if (factor_.info() != Eigen::Success) return failed_likelihood;
  Eigen::VectorXd alpha = factor_.solve(y_);
  // R&W eq. 2.30: log p(y|X) = -1/2 y^T alpha - sum_i log L_ii - n/2 log(2 pi)
  const double lml = -0.5 * y_.dot(alpha) - factor_.matrixLLT().diagonal().array().log().sum() -
                     0.5 * static_cast<double>(n) * std::log(2.0 * pi);
  if (!std::isfinite(lml)) return failed_likelihood;
  if (keep) {
    chol_lower_ = factor_.matrixL();
    alpha_ = std::move(alpha);
    theta_ = theta;
    lml_ = lml;
  }
  return lml;
}

Eigen::VectorXd GaussianProcess::optimise_theta() {
  const int d = static_cast<int>(x_.cols());
  const int m = d + 1 + (options_.learn_noise ? 1 : 0);
  std::vector<double> lower(static_cast<std::size_t>(m)), upper(static_cast<std::size_t>(m));
  for (int k = 0; k < d; ++k) {
    lower[static_cast<std::size_t>(k)] = std::log(min_length);
    upper[static_cast<std::size_t>(k)] = std::log(max_length);
  }
  lower[static_cast<std::size_t>(d)] = std::log(min_signal);
  upper[static_cast<std::size_t>(d)] = std::log(max_signal);
  if (options_.learn_noise) {
    lower[static_cast<std::size_t>(d + 1)] = std::log(min_noise);
    upper[static_cast<std::size_t>(d + 1)] = std::log(max_noise);
  }

  auto objective = [](unsigned dim, const double* t, double*, void* data) {
    auto* self = static_cast<GaussianProcess*>(data);
    return self->evaluate(Eigen::Map<const Eigen::VectorXd>(t, static_cast<Eigen::Index>(dim)), false);
  };
  nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(m));
  opt.set_lower_bounds(lower);
  opt.set_upper_bounds(upper);
  opt.set_max_objective(objective, this);
  opt.set_maxeval(options_.max_evaluations);
  opt.set_xtol_rel(1e-4);

  Random rng(options_.seed);
  std::vector<double> best_theta;
  double best = -std::numeric_limits<double>::infinity();
  for (int start = 0; start <= std::max(0, options_.restarts); ++start) {
    std::vector<double> t(static_cast<std::size_t>(m));
    for (int k = 0; k < d; ++k)  // the default start, then log-uniform lengths in [0.05, 2]
      t[static_cast<std::size_t>(k)] = start == 0 ? std::log(0.3) : rng.uniform(std::log(0.05), std::log(2.0));
    t[static_cast<std::size_t>(d)] = start == 0 ? 0.0 : rng.uniform(std::log(0.2), std::log(5.0));
    if (options_.learn_noise) t[static_cast<std::size_t>(d + 1)] = start == 0 ? std::log(1e-3) : rng.uniform(std::log(1e-6), std::log(0.1));
    double value = failed_likelihood;
    try {
      opt.optimize(t, value);
    } catch (const std::exception&) {
      // A failed local search (round-off) keeps whatever point it reached.
      value = evaluate(Eigen::Map<const Eigen::VectorXd>(t.data(), m), false);
    }
    if (!std::all_of(t.begin(), t.end(), [](double v) { return std::isfinite(v); })) continue;
    if (value > best) {
      best = value;
      best_theta = t;
    }
  }
  return Eigen::Map<const Eigen::VectorXd>(best_theta.data(), m);
}

void GaussianProcess::fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& noise_variance) {
  standardise(X, y, noise_variance);
  const Eigen::VectorXd theta = optimise_theta();
  if (evaluate(theta, true) <= failed_likelihood) throw Error("GP fit failed: covariance matrix not positive definite");
}

void GaussianProcess::fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& noise_variance,
                          const GpHyperparameters& fixed) {
  standardise(X, y, noise_variance);
  const Eigen::Index d = x_.cols();
  if (static_cast<Eigen::Index>(fixed.length_scales.size()) != d)
    throw ParameterError("GP hyperparameters", "need one length scale per input dimension");
  Eigen::VectorXd theta(d + 1 + (options_.learn_noise ? 1 : 0));
  for (Eigen::Index k = 0; k < d; ++k) {
    require_positive("GP length scale", fixed.length_scales[static_cast<std::size_t>(k)]);
    theta(k) = std::log(fixed.length_scales[static_cast<std::size_t>(k)] / x_scale_(k));
  }
  require_positive("GP signal variance", fixed.signal_variance);
  theta(d) = std::log(fixed.signal_variance / (y_scale_ * y_scale_));
  if (options_.learn_noise) theta(d + 1) = std::log(std::max(fixed.noise_variance / (y_scale_ * y_scale_), min_noise));
  if (evaluate(theta, true) <= failed_likelihood) throw Error("GP fit failed: covariance matrix not positive definite");
}

Eigen::VectorXd GaussianProcess::cross_covariance(const Eigen::VectorXd& xs) const {
  const Eigen::Index n = x_.rows(), d = x_.cols();
  if (xs.size() != d) throw ParameterError("GP prediction point", "dimension differs from the training inputs");
  const double signal = std::exp(theta_(d));
  Eigen::VectorXd inv_len2(d);
  for (Eigen::Index k = 0; k < d; ++k) inv_len2(k) = std::exp(-2.0 * theta_(k));
  const Eigen::VectorXd z = scaled(xs);
  Eigen::VectorXd k_star(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const double r2 = (x_.row(i).transpose() - z).array().square().matrix().dot(inv_len2);
    k_star(i) = kernel_value(options_.kernel, signal, r2);
  }
  return k_star;
}

double GaussianProcess::covariance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const {
  if (!fitted()) throw Error("GaussianProcess::covariance called before fit");
  const Eigen::Index d = x_.cols();
  if (a.size() != d || b.size() != d) throw ParameterError("GP covariance points", "dimension differs from the training inputs");
  double r2 = 0;
  for (Eigen::Index k = 0; k < d; ++k) r2 += std::pow((a(k) - b(k)) / x_scale_(k), 2) * std::exp(-2.0 * theta_(k));
  return kernel_value(options_.kernel, std::exp(theta_(d)), r2) * y_scale_ * y_scale_;
}

double GaussianProcess::predict_mean(const Eigen::VectorXd& x) const {
  if (!fitted()) throw Error("GaussianProcess::predict called before fit");
  return y_mean_ + y_scale_ * cross_covariance(x).dot(alpha_);  // R&W eq. 2.25
}

GpPrediction GaussianProcess::predict(const Eigen::VectorXd& x) const {
  if (!fitted()) throw Error("GaussianProcess::predict called before fit");
  const Eigen::VectorXd k_star = cross_covariance(x);
  const Eigen::VectorXd v = chol_lower_.triangularView<Eigen::Lower>().solve(k_star);
  const double signal = std::exp(theta_(x_.cols()));
  // R&W eq. 2.26 (Algorithm 2.1): V[f*] = k(x*,x*) - v^T v, v = L^-1 k*
  const double var = std::max(0.0, signal - v.squaredNorm());
  return {y_mean_ + y_scale_ * k_star.dot(alpha_), var * y_scale_ * y_scale_};
}

GaussianProcess::Joint GaussianProcess::predict_joint(const Eigen::MatrixXd& Xs) const {
  if (!fitted()) throw Error("GaussianProcess::predict called before fit");
  const Eigen::Index m = Xs.rows(), n = x_.rows();
  Eigen::MatrixXd k_star(n, m);
  for (Eigen::Index j = 0; j < m; ++j) k_star.col(j) = cross_covariance(Xs.row(j).transpose());
  const Eigen::MatrixXd v = chol_lower_.triangularView<Eigen::Lower>().solve(k_star);
  Joint out;
  out.mean = (k_star.transpose() * alpha_).array() * y_scale_ + y_mean_;
  Eigen::MatrixXd prior(m, m);
  for (Eigen::Index j = 0; j < m; ++j)
    for (Eigen::Index i = 0; i < m; ++i)
      prior(i, j) = covariance(Xs.row(i).transpose(), Xs.row(j).transpose());
  // R&W eq. 2.24: cov(f*) = K(X*, X*) - V^T V, V = L^-1 K(X, X*)
  out.covariance = prior - v.transpose() * v * (y_scale_ * y_scale_);
  for (Eigen::Index i = 0; i < m; ++i) out.covariance(i, i) = std::max(0.0, out.covariance(i, i));
  return out;
}

std::vector<GpPrediction> GaussianProcess::leave_one_out() const {
  if (!fitted()) throw Error("GaussianProcess::leave_one_out called before fit");
  const Eigen::Index n = x_.rows();
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd l_inv = chol_lower_.triangularView<Eigen::Lower>().solve(identity);
  const Eigen::VectorXd k_inv_diag = l_inv.colwise().squaredNorm().transpose();  // diag(L^-T L^-1)
  std::vector<GpPrediction> out(static_cast<std::size_t>(n));
  for (Eigen::Index i = 0; i < n; ++i) {
    // R&W eq. 5.12: mu_i = y_i - [K^-1 y]_i / [K^-1]_ii, sigma_i^2 = 1 / [K^-1]_ii
    const double mu = y_(i) - alpha_(i) / k_inv_diag(i);
    out[static_cast<std::size_t>(i)] = {y_mean_ + y_scale_ * mu, y_scale_ * y_scale_ / k_inv_diag(i)};
  }
  return out;
}

std::vector<GpPrediction> GaussianProcess::leave_group_out(const std::vector<int>& group) const {
  if (!fitted()) throw Error("GaussianProcess::leave_group_out called before fit");
  const Eigen::Index n = x_.rows();
  if (static_cast<Eigen::Index>(group.size()) != n) throw ParameterError("GP groups", "one group per training point expected");
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd l_inv = chol_lower_.triangularView<Eigen::Lower>().solve(identity);
  const Eigen::MatrixXd k_inv = l_inv.transpose() * l_inv;
  std::vector<GpPrediction> out(static_cast<std::size_t>(n));
  std::vector<bool> done(static_cast<std::size_t>(n), false);
  for (Eigen::Index i = 0; i < n; ++i) {
    if (done[static_cast<std::size_t>(i)]) continue;
    std::vector<Eigen::Index> b;
    for (Eigen::Index j = 0; j < n; ++j)
      if (group[static_cast<std::size_t>(j)] == group[static_cast<std::size_t>(i)]) b.push_back(j);
    const auto m = static_cast<Eigen::Index>(b.size());
    Eigen::MatrixXd kbb(m, m);
    Eigen::VectorXd ab(m);
    for (Eigen::Index r = 0; r < m; ++r) {
      ab(r) = alpha_(b[static_cast<std::size_t>(r)]);
      for (Eigen::Index c = 0; c < m; ++c) kbb(r, c) = k_inv(b[static_cast<std::size_t>(r)], b[static_cast<std::size_t>(c)]);
    }
    const Eigen::MatrixXd cov = kbb.inverse();
    const Eigen::VectorXd shift = cov * ab;
    for (Eigen::Index r = 0; r < m; ++r) {
      const Eigen::Index j = b[static_cast<std::size_t>(r)];
      out[static_cast<std::size_t>(j)] = {y_mean_ + y_scale_ * (y_(j) - shift(r)), y_scale_ * y_scale_ * cov(r, r)};
      done[static_cast<std::size_t>(j)] = true;
    }
  }
  return out;
}

GpHyperparameters GaussianProcess::hyperparameters() const {
  GpHyperparameters h;
  if (!fitted()) return h;
  const Eigen::Index d = x_.cols();
  for (Eigen::Index k = 0; k < d; ++k) h.length_scales.push_back(std::exp(theta_(k)) * x_scale_(k));
  h.signal_variance = std::exp(theta_(d)) * y_scale_ * y_scale_;
  h.noise_variance = options_.learn_noise ? std::exp(theta_(d + 1)) * y_scale_ * y_scale_ : 0.0;
  return h;
}

}  // namespace grancal::calibration
