#pragma once
// The surrogate behind the posterior: what a simulation would give at parameters it was not
// run at, with an honest uncertainty. A drum's angle is smooth in the friction coefficients
// except where the bed stops slipping on the wall: there it jumps (the quick drum: ~15 deg
// between mu 0.2 and 0.5). One Gaussian process through both sides smooths that step and is
// over-confident on it (examples/README.md). So the runs are split by regime:
//   - a classifier of "slipping" runs: a GP on the labels +1 (slipping) / -1 over
//     (parameters, condition), read as p = Phi(m / sqrt(v + s_n^2)) (least-squares
//     classification, Rasmussen & Williams 2006 section 6.5, with the probit link); its
//     mean is a linear trend in the inputs, fitted to the labels by least squares, and the GP
//     models the labels' residuals about it (R&W section 2.7, explicit basis functions, here
//     with the trend's coefficients fixed at their least-squares values): far from every run
//     the latent follows the trend, so the parts of the box that lie on the rolling side of
//     the runs are read as rolling, not as even odds (a zero-mean GP reverts there to the
//     labels' mean, p about 0.45-0.6, and the slipping branch then "explains" a low angle anywhere);
//     its kernel is isotropic in the inputs' ranges (one length, chosen from a few by the
//     marginal likelihood), signal variance the residuals' variance, noise 1 % of it;
//   - per observable, one GP through the non-slipping runs and one through the slipping runs
//     (Matern 5/2 ARD over (parameters, condition), learned nugget);
//   - their mixture at a query: mean p m_s + (1 - p) m_n; covariance over the queries of one
//     observable P K_s P + Q K_n Q plus, on the diagonal, the rest of the mixture's variance
//     p(1-p)(K_s + K_n + (m_s - m_n)^2) (P = diag(p), Q = diag(1 - p)); positive
//     semi-definite, and exact where p is 0 or 1. Observables are taken as independent.
// A regime with fewer than min_regime_runs values of an observable has no GP: its prediction
// is the mean of those values with the variance of all values of that observable (wide).
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "grancal/calibration/eigen.hpp"
#include "grancal/calibration/gaussian_process.hpp"

namespace grancal::calibration {

// One simulated value: observable `observable` (0 = the mean dynamic angle; the caller names
// the others) of one run at a parameter set and condition (drum speed), with its standard error.
struct SimulatedValue {
  std::vector<double> params;
  double condition = 0;
  int observable = 0;
  double value = 0;
  double standard_error = 0;
  bool slipping = false;  // the run's regime was "slipping"
  int run = 0;
};

inline constexpr int min_regime_runs = 3;

// One query: an observable at a condition.
struct Query {
  double condition = 0;
  int observable = 0;
};

struct SurrogatePrediction {
  Eigen::VectorXd mean;          // per query
  Eigen::MatrixXd covariance;    // of the latent (long-run) value, queries of different observables uncorrelated
  Eigen::VectorXd nugget;        // per query: a single simulation's scatter about the latent value (learned)
  Eigen::VectorXd slipping;      // per query: probability that a run there slips
};

// The two regimes apart, for a likelihood that mixes them per regime pattern (posterior.hpp):
// index 0 the runs that hold, 1 the runs that slip. Covariances couple queries of one observable.
struct BranchPrediction {
  Eigen::VectorXd mean[2];
  Eigen::MatrixXd covariance[2];
  Eigen::VectorXd nugget[2];
  Eigen::VectorXd slipping;  // per query
};

struct LooSummary {
  int points = 0;
  double rmse = 0, max_abs_error = 0, mean_z2 = 0;
  double within_68 = 0, within_95 = 0;  // share of |e| <= 1 sd and <= 1.96 sd
  int regime_misclassified = 0;         // runs whose left-out slip probability is on the wrong side of 1/2
};

class RegimeSurrogate {
 public:
  // Throws ParameterError for no values, mixed dimensions or non-finite values.
  void fit(const std::vector<SimulatedValue>& values, int observables, std::uint64_t seed = 11);
  SurrogatePrediction predict(const std::vector<double>& params, const std::vector<Query>& queries) const;
  BranchPrediction predict_branches(const std::vector<double>& params, const std::vector<Query>& queries) const;
  // Closed-form leave-one-out of every value through the whole mixture, leaving out its whole
  // parameter set (all its speeds) from the classifier and its regime's GP: e = mean - value,
  // sd from the mixture's variance plus that value's noise. Per observable.
  std::vector<LooSummary> leave_one_out() const;
  nlohmann::json describe(const std::vector<std::string>& parameter_names,
                          const std::vector<std::string>& observable_names) const;
  int observables() const { return static_cast<int>(models_.size()); }
  int dimension() const { return dims_; }
  int slipping_runs() const { return slipping_runs_; }

 private:
  struct Branch {  // one regime of one observable
    bool has_gp = false;
    GaussianProcess gp;
    double constant_mean = 0, constant_variance = 0;
    std::vector<std::size_t> members;  // indices into values_
  };
  struct Model {
    Branch rolling, slipping;  // "rolling": every regime but slipping
    double spread = 0;          // variance of all values of the observable
  };
  void fit_branch(Branch& b, int observable, bool slipping, std::uint64_t seed);
  void fit_classifier(std::uint64_t seed);
  double slip_probability(const Eigen::VectorXd& x) const;
  double classifier_trend(const Eigen::VectorXd& x) const;  // the latent's linear mean at x
  Eigen::VectorXd input(const std::vector<double>& params, double condition) const;

  int dims_ = 0;
  std::vector<SimulatedValue> values_;
  std::vector<Model> models_;
  bool has_classifier_ = false;
  double constant_slip_ = 0;  // all runs of one regime: 0 or 1
  GaussianProcess classifier_;                  // on the labels' residuals about the trend
  Eigen::VectorXd trend_;                       // intercept, then one slope per input (unit-scaled)
  Eigen::VectorXd trend_offset_, trend_scale_;  // the inputs' unit scaling: (x - offset) / scale
  std::vector<std::size_t> classifier_members_;  // indices into values_ (observable 0)
  int slipping_runs_ = 0;
};

}  // namespace grancal::calibration
