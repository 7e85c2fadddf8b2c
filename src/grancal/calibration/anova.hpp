#pragma once
// Analysis of variance for a two-factor design (the thesis's friction factorial): sums of
// squares, F statistics and p-values, following Montgomery, Design and Analysis of
// Experiments, section 5.3 (r replicates per cell) and 5.3.7 (Tukey's one-degree-of-freedom
// test for non-additivity when r = 1).
#include <cmath>
#include <string>
#include <utility>
#include <vector>

namespace grancal::calibration {

struct AnovaRow {
  std::string source;
  double sum_squares = 0;
  int dof = 0;
  double mean_square = 0;
  double f = NAN;
  double p = NAN;
};

// rows: A, B, AB (or "Tukey non-additivity" when r == 1), Error, Total
struct AnovaTable {
  std::vector<AnovaRow> rows;
  const AnovaRow& row(const std::string& source) const;  // throws Error if absent
};

// Two-factor ANOVA with interaction (A x B, r replicates per cell, r >= 1). Observation i
// has factor levels a_levels_of_obs[i], b_levels_of_obs[i] and response y[i]. The design must
// be balanced (every A x B cell holds the same number r >= 1 of observations), each factor
// must have at least two levels; otherwise ParameterError.
AnovaTable two_factor_anova(const std::vector<double>& a_levels_of_obs, const std::vector<double>& b_levels_of_obs,
                            const std::vector<double>& y);

// Main effects: mean response at each level of a factor, sorted by level.
std::vector<std::pair<double, double>> main_effect(const std::vector<double>& level_of_obs, const std::vector<double>& y);

// Upper tail P(F > f) of the F distribution with (d1, d2) degrees of freedom:
// I_{d2/(d2 + d1 f)}(d2/2, d1/2) (A&S 26.6.2 with the regularised incomplete beta).
double f_distribution_sf(double f, double d1, double d2);

// Distinct values of `values`, sorted; values closer than 1e-9 (relative) count as one.
std::vector<double> distinct_levels(const std::vector<double>& values);

}  // namespace grancal::calibration
