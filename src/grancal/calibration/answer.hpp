#pragma once
// The answer a calibration campaign exists for: which friction coefficients reproduce the
// measured dynamic angles of repose, how well, and how sharply they are pinned down.
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

namespace grancal::calibration {

// One simulated run: its parameters (e.g. rolling, static friction), the condition (drum
// speed, rpm), the measured simulated angle (deg) and its standard error (deg).
struct Observation {
  std::vector<double> params;
  double condition = 0;
  double angle = 0;
  double angle_stderr = 0;
  int run = 0;
};

// One laboratory measurement; uncertainty is 1 sigma (deg).
struct Measurement {
  double condition = 0;
  double angle = 0;
  double uncertainty = 0;
};

struct AnswerOptions {
  double coverage_sigma = 1.0;  // agreement "within uncertainty" = |pred - meas| <= k*sqrt(u^2 + var_pred)
  int region_grid = 41;         // grid per parameter for the acceptable region
  std::vector<std::string> parameter_names;         // default p0, p1, ...
  std::vector<std::pair<double, double>> bounds;    // default: the observed range of each parameter
  std::vector<double> weights;                      // weight per condition (default 1)
};

// Returns JSON with
//   per_condition_best: Table 7 layout [{condition, measured, run, params, simulated}], the
//       simulated run closest to each measurement;
//   best_overall: {params, objective, weighted_error, per_condition [{condition, measured,
//       uncertainty, predicted, predicted_sd, within_uncertainty, nearest_simulated}]}, the
//       surrogate minimiser of objective = sum_c w_c ((pred_c - meas_c) / u_c)^2;
//   surrogate: {kind, loo_rmse, loo_max_abs_error, loo_mean_z2, loo_within_2sd, hyperparameters};
//   acceptable_region: {coverage_sigma, grid, count, fraction, ranges {name: [lo, hi]},
//       points, contains_best}, the grid points agreeing with every measurement;
//   factorial: per condition {condition, runs, main_effects {name: [[level, mean], ...]},
//       anova [rows]} where the observations at that condition form a full factorial;
//   maps: for two parameters, {parameters, axes {name: [...]}, per_condition [{condition,
//       measured, predicted [...], misfit [...]}]}, the surrogate's predicted angle and misfit
//       (pred - meas) / sqrt(u^2 + var_pred) on a 25 x 25 grid (first parameter slowest); else null;
//   notes: warnings (e.g. extrapolation).
// Throws ParameterError on inconsistent input.
nlohmann::json analyse(const std::vector<Observation>& obs, const std::vector<Measurement>& meas,
                       const AnswerOptions& opt);

}  // namespace grancal::calibration
