#pragma once
// Surrogate-guided search (Bayesian optimisation) on a scalar objective to MINIMISE, e.g. the
// sum over drum speeds of squared normalised angle errors. A maximin Latin hypercube first,
// then each point maximises the expected improvement (Jones, Schonlau & Welch 1998, eq. 15)
// of a Gaussian process fitted to the objective; the last fifth of the budget minimises the
// GP's posterior mean instead (exploitation). Points handed out but not
// yet reported are "kriging believers": they enter the GP at its own predicted mean, which
// leaves the mean unchanged and shrinks the variance there, so a batch spreads out.
#include "grancal/calibration/eigen.hpp"
#include <cstdint>
#include <utility>
#include <vector>

#include "grancal/core/random.hpp"

namespace grancal::calibration {

struct SearchOptions {
  int initial_points = 8;         // Latin hypercube points before the surrogate takes over
  int budget = 30;                // maximum number of evaluations
  double min_improvement = 1e-3;  // an evaluation improves when it lowers the best objective by more than this
  int patience = 5;               // converged after this many evaluations (past the initial ones) without
                                  // improvement, once the surrogate's expected improvement is below min_improvement
  std::uint64_t seed = 1;
  int candidates = 2000;          // random candidates screened for the expected-improvement maximum
};

class SurrogateSearch {
 public:
  // bounds: [lo, hi] per parameter (lo < hi). Throws ParameterError on bad bounds or options.
  SurrogateSearch(std::vector<std::pair<double, double>> bounds, SearchOptions options);

  // Next point to evaluate; may be called several times before report() (batch / parallel
  // workers). Throws Error when done() or when evaluations() + pending() reached the budget.
  std::vector<double> next();
  // Result of one evaluation; x need not have come from next() (e.g. a resumed campaign).
  // Throws ParameterError for a wrong dimension, a point outside the bounds or a non-finite objective.
  void report(const std::vector<double>& x, double objective);

  // Budget reached, or converged: `patience` evaluations without improvement and the
  // surrogate's largest expected improvement (at the latest proposal) below min_improvement.
  bool done() const;
  std::vector<double> best_x() const;
  double best_objective() const;  // +infinity before the first report
  int evaluations() const { return static_cast<int>(values_.size()); }
  int pending() const { return static_cast<int>(pending_.size()); }

 private:
  Eigen::VectorXd to_unit(const std::vector<double>& x) const;
  std::vector<double> from_unit(const Eigen::VectorXd& u) const;
  Eigen::VectorXd propose();
  Eigen::VectorXd random_unit_point();

  std::vector<std::pair<double, double>> bounds_;
  SearchOptions options_;
  std::vector<Eigen::VectorXd> initial_;   // the Latin hypercube, unit cube
  std::size_t initial_issued_ = 0;
  std::vector<Eigen::VectorXd> points_;    // evaluated, unit cube
  std::vector<double> values_;             // their objectives
  std::vector<Eigen::VectorXd> pending_;   // handed out, not reported
  std::size_t best_ = 0;
  int since_improvement_ = 0;
  double last_expected_improvement_ = 0;  // of the latest proposal, in objective units; +inf when not surrogate-chosen
  Random rng_;
};

}  // namespace grancal::calibration
