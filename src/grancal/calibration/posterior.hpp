#pragma once
// The posterior over the calibrated parameters, given measurements and a surrogate of the
// simulations (surrogate.hpp).
//
// Likelihood. The measurements m (one per condition and observable) are taken as one draw of
// a mixture over the regime pattern z (which conditions slip), weighted by the classifier's
// probabilities P(z) = prod_c p_c^z_c (1 - p_c)^(1 - z_c):
//   m ~ sum_z P(z) N(mu_z(theta), S_z(theta) + diag(nugget_z(theta) + u^2)),
// mu_z and S_z the surrogate's mean and covariance of the long-run simulated values in those
// regimes (S couples the conditions of one regime: the surrogate's error at one parameter set
// is shared by its speeds), nugget the scatter of one simulation about that value (learned
// beyond the runs' standard errors), u the measurement's 1-sigma uncertainty. Conditions whose
// regime is certain (p < 1e-9 or > 1 - 1e-9) are fixed; with more than 8 unsure conditions
// the mixture's moment-matched Gaussian is used instead. A condition's weight w multiplies its residual's precision by w (w = 1:
// plain likelihood; w = 0: ignored).
// Prior: uniform over the parameter bounds (the box), zero outside.
// The posterior is evaluated on a regular grid over the box (each node one equal cell);
// credible regions are highest-posterior-density sets of nodes.
#include <cstdint>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "grancal/calibration/surrogate.hpp"

namespace grancal::calibration {

struct MeasuredValue {
  double condition = 0;
  int observable = 0;
  double value = 0;
  double uncertainty = 0;  // 1 sigma, > 0
  double weight = 1;
};

struct PosteriorOptions {
  std::vector<std::string> names;                  // parameter names
  std::vector<std::pair<double, double>> bounds;   // the prior's box, lo < hi
  int grid = 41;                                   // nodes per parameter (thinned so the grid stays <= max_nodes)
  int max_nodes = 40000;
  int samples = 1000;                              // posterior draws written out
  std::uint64_t seed = 5;
};

// A 1-D marginal on the grid axis.
struct Marginal {
  std::vector<double> axis, density;  // density normalised to integrate to 1 over the axis
  double mean = 0, sd = 0;
  std::pair<double, double> hpd68, hpd95;  // hull of the highest-density nodes holding 68 / 95 % (cell edges)
};

class Posterior {
 public:
  // Throws ParameterError for inconsistent input (a measurement's observable the surrogate
  // lacks, bounds of the wrong size, u <= 0, a negative weight).
  Posterior(const RegimeSurrogate& surrogate, std::vector<MeasuredValue> measurements, PosteriorOptions options);

  double log_likelihood(const std::vector<double>& params) const;  // -inf outside the box
  // The smallest credible level whose highest-density region holds params: the posterior mass
  // of the nodes denser than params (0 at the MAP, -> 1 far from it); 1 outside the box.
  double credibility(const std::vector<double>& params) const;
  const std::vector<double>& map() const { return map_; }
  Marginal marginal(std::size_t k) const;
  Eigen::MatrixXd correlation() const;
  Eigen::VectorXd mean() const;
  // Nodes inside the level-HPD region (true), in grid order.
  std::vector<bool> region(double level) const;
  // Draws from the posterior: a node by its mass, then uniformly within its cell.
  std::vector<std::vector<double>> samples(int n, std::uint64_t seed) const;

  const std::vector<std::vector<double>>& axes() const { return axes_; }
  const std::vector<double>& node_mass() const { return mass_; }       // sums to 1
  const std::vector<double>& node_log_density() const { return log_density_; }  // unnormalised
  std::vector<double> node(std::size_t index) const;
  std::size_t nodes() const { return mass_.size(); }
  const PosteriorOptions& options() const { return options_; }
  const std::vector<MeasuredValue>& measurements() const { return meas_; }
  const RegimeSurrogate& surrogate() const { return surrogate_; }

  // JSON: prior, map {params, log_likelihood, per_measurement}, marginals {name: {mean, sd,
  // interval_68, interval_95, axis, density}}, correlation, region_95 {nodes, share_of_box,
  // ranges}, grid {axes, log_density, credibility}, samples.
  nlohmann::json to_json(const std::vector<std::string>& observable_names) const;

 private:
  double log_likelihood_unchecked(const std::vector<double>& params) const;
  double log_likelihood_moments(const std::vector<double>& params) const;
  static constexpr std::size_t max_open_conditions = 8;  // 2^8 regime patterns at most
  std::vector<double> polish(std::vector<double> start) const;

  const RegimeSurrogate& surrogate_;
  std::vector<MeasuredValue> meas_;
  std::vector<Query> queries_;
  std::vector<double> conditions_;         // distinct conditions
  std::vector<std::size_t> condition_of_;  // per measurement
  PosteriorOptions options_;
  std::vector<std::vector<double>> axes_;
  std::vector<double> log_density_, mass_;
  std::vector<std::size_t> order_;        // nodes by decreasing density
  std::vector<double> cumulative_;        // mass of order_[0..i]
  std::vector<double> map_;
};

// The same credibility as Posterior::credibility, from the "grid" of Posterior::to_json (what
// calibration.json holds): the log density at params by multilinear interpolation between the
// nodes, then the mass of the denser nodes. Throws ParameterError for a point outside the
// grid's box or of the wrong size.
double credibility_from_grid(const nlohmann::json& grid, const std::vector<double>& params);

}  // namespace grancal::calibration
