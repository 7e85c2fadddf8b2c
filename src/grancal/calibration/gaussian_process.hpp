#pragma once
// Gaussian-process regression (kriging), the surrogate behind the calibration search and the
// answer. Zero-mean GP on standardised targets with an ARD kernel over inputs scaled to the
// unit cube; hyperparameters by maximising the log marginal likelihood.
// Reference: Rasmussen & Williams, Gaussian Processes for Machine Learning (2006), "R&W".
#include "grancal/calibration/eigen.hpp"
#include <cstdint>
#include <vector>

namespace grancal::calibration {

struct GpPrediction {
  double mean = 0, variance = 0;  // variance of the latent function (observation noise excluded)
};

// Relative jitter: jitter x signal variance is added to the covariance diagonal so that
// noise-free data factorise.
inline constexpr double gp_jitter = 1e-8;

enum class GpKernel { matern52, squared_exponential };

struct GpOptions {
  GpKernel kernel = GpKernel::matern52;
  int restarts = 4;             // random starts of the likelihood maximisation, beyond the default start
  std::uint64_t seed = 7;       // for the random starts
  bool learn_noise = false;     // also fit a homoscedastic noise variance added to the given per-point one
  int max_evaluations = 300;    // likelihood evaluations per start
};

// Hyperparameters in the units of the data (not the scaled ones the GP works in).
struct GpHyperparameters {
  std::vector<double> length_scales;  // one per input dimension
  double signal_variance = 1;         // prior variance of the function
  double noise_variance = 0;          // learned homoscedastic noise (0 unless learn_noise)
};

class GaussianProcess {  // zero-mean on standardised targets, Matern 5/2 or squared-exponential ARD kernel
 public:
  GaussianProcess() = default;
  explicit GaussianProcess(GpOptions options) : options_(options) {}

  // X: n x d inputs (each row one point), y: n targets, noise_variance: per-point observation
  // variance (e.g. squared standard error of the measured angle) — may be all zero (a small
  // jitter is added). Hyperparameters by maximising the log marginal likelihood (NLopt BOBYQA,
  // several restarts, bounded). Throws ParameterError on inconsistent or non-finite input.
  void fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& noise_variance);
  // Same, with the hyperparameters given instead of fitted (e.g. kriging-believer updates).
  void fit(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& noise_variance,
           const GpHyperparameters& fixed);

  GpPrediction predict(const Eigen::VectorXd& x) const;  // R&W eqs. 2.25-2.26
  double predict_mean(const Eigen::VectorXd& x) const;   // mean only, O(n)
  // Joint prediction at the rows of Xs (m x d): the mean vector and the m x m covariance of
  // the latent function (R&W eqs. 2.23-2.24), e.g. one parameter set at several drum speeds.
  struct Joint {
    Eigen::VectorXd mean;
    Eigen::MatrixXd covariance;
  };
  Joint predict_joint(const Eigen::MatrixXd& Xs) const;

  // Closed-form leave-one-out predictions of each training target (R&W eq. 5.12); the
  // variance here includes that point's observation noise.
  std::vector<GpPrediction> leave_one_out() const;
  // The same with whole groups left out at once (group[i]: the group of training point i, e.g.
  // its parameter set, so that a set's other speeds do not vouch for it): for a group B,
  // mu_B = y_B - ([K^-1]_BB)^-1 [K^-1 y]_B, Sigma_B = ([K^-1]_BB)^-1 (the block form of R&W
  // eq. 5.12). Returns each point's marginal prediction.
  std::vector<GpPrediction> leave_group_out(const std::vector<int>& group) const;

  // Prior covariance k(a, b) of the fitted kernel, in the units of the data.
  double covariance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) const;
  // Prior mean: the mean of the training targets (the GP is zero-mean on centred targets).
  double prior_mean() const { return y_mean_; }

  bool fitted() const { return alpha_.size() > 0; }
  int size() const { return static_cast<int>(x_.rows()); }
  int dimension() const { return static_cast<int>(x_.cols()); }
  double log_marginal_likelihood() const { return lml_; }  // in the standardised units, R&W eq. 2.30
  GpHyperparameters hyperparameters() const;
  const GpOptions& options() const { return options_; }

 private:
  // theta = [log length (d, scaled units), log signal variance, log noise variance (if learned)]
  void standardise(const Eigen::MatrixXd& X, const Eigen::VectorXd& y, const Eigen::VectorXd& noise_variance);
  double evaluate(const Eigen::VectorXd& theta, bool keep);  // log marginal likelihood; keeps factor if asked
  Eigen::VectorXd optimise_theta();
  Eigen::VectorXd scaled(const Eigen::VectorXd& x) const;
  Eigen::VectorXd cross_covariance(const Eigen::VectorXd& xs) const;

  GpOptions options_;
  Eigen::VectorXd x_offset_, x_scale_;
  double y_mean_ = 0, y_scale_ = 1;
  Eigen::MatrixXd x_;                       // scaled inputs, n x d
  Eigen::VectorXd y_, noise_;               // standardised targets and noise variances
  std::vector<Eigen::MatrixXd> sq_diff_;    // per dimension (x_ik - x_jk)^2
  Eigen::VectorXd theta_;
  Eigen::MatrixXd chol_lower_;              // L with L L^T = K + diag(noise)
  Eigen::VectorXd alpha_;                   // (K + diag(noise))^-1 y
  double lml_ = 0;
  Eigen::MatrixXd workspace_;               // covariance under construction (likelihood search)
  // its Cholesky factorisation, storage reused. Built from a 1 x 1 matrix: a default LLT
  // leaves its info flag uninitialised, and copying an unfitted process would read it (UBSan).
  Eigen::LLT<Eigen::MatrixXd> factor_{Eigen::MatrixXd::Identity(1, 1)};
};

}  // namespace grancal::calibration
