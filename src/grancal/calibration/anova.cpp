#include "grancal/calibration/anova.hpp"

#include <algorithm>
#include <fmt/format.h>

#include "grancal/calibration/statistics.hpp"
#include "grancal/core/error.hpp"

namespace grancal::calibration {
namespace {

bool same_level(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max({1.0, std::fabs(a), std::fabs(b)}); }

std::size_t level_index(const std::vector<double>& levels, double value) {
  for (std::size_t i = 0; i < levels.size(); ++i)
    if (same_level(levels[i], value)) return i;
  throw Error("internal: level not found");
}

double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return s / static_cast<double>(v.size());
}

AnovaRow make_row(std::string source, double ss, int dof) {
  AnovaRow r;
  r.source = std::move(source);
  r.sum_squares = ss;
  r.dof = dof;
  r.mean_square = dof > 0 ? ss / dof : NAN;
  return r;
}

void set_f_test(AnovaRow& row, const AnovaRow& error) {
  if (error.dof <= 0 || row.dof <= 0) return;  // no error estimate: F undefined
  row.f = row.mean_square / error.mean_square;
  row.p = f_distribution_sf(row.f, row.dof, error.dof);
}

// cells[i][j]: the responses at A level i, B level j.
struct Cells {
  std::vector<double> a_levels, b_levels;
  std::vector<std::vector<std::vector<double>>> y;
  int replicates = 0;
};

Cells group_cells(const std::vector<double>& a, const std::vector<double>& b, const std::vector<double>& y) {
  if (a.size() != y.size() || b.size() != y.size())
    throw ParameterError("ANOVA data", "factor levels and responses must have the same length");
  Cells c;
  c.a_levels = distinct_levels(a);
  c.b_levels = distinct_levels(b);
  if (c.a_levels.size() < 2 || c.b_levels.size() < 2)
    throw ParameterError("ANOVA data", "each factor needs at least two levels");
  c.y.assign(c.a_levels.size(), std::vector<std::vector<double>>(c.b_levels.size()));
  for (std::size_t k = 0; k < y.size(); ++k)
    c.y[level_index(c.a_levels, a[k])][level_index(c.b_levels, b[k])].push_back(y[k]);
  c.replicates = static_cast<int>(c.y[0][0].size());
  for (const auto& row : c.y)
    for (const auto& cell : row)
      if (static_cast<int>(cell.size()) != c.replicates || cell.empty())
        throw ParameterError("ANOVA data", fmt::format("design must be balanced with >= 1 observation per cell "
                                                       "(first cell has {}, another has {})",
                                                       c.replicates, cell.size()));
  return c;
}

}  // namespace

const AnovaRow& AnovaTable::row(const std::string& source) const {
  for (const AnovaRow& r : rows)
    if (r.source == source) return r;
  throw Error("ANOVA table has no row '" + source + "'");
}

std::vector<double> distinct_levels(const std::vector<double>& values) {
  std::vector<double> sorted = values;
  std::sort(sorted.begin(), sorted.end());
  std::vector<double> levels;
  for (double v : sorted)
    if (levels.empty() || !same_level(levels.back(), v)) levels.push_back(v);
  return levels;
}

AnovaTable two_factor_anova(const std::vector<double>& a_levels_of_obs, const std::vector<double>& b_levels_of_obs,
                            const std::vector<double>& y) {
  const Cells c = group_cells(a_levels_of_obs, b_levels_of_obs, y);
  const std::size_t na = c.a_levels.size(), nb = c.b_levels.size();
  const double r = c.replicates;
  const double grand = mean(y);
  std::vector<double> a_mean(na, 0.0), b_mean(nb, 0.0);
  std::vector<std::vector<double>> cell_mean(na, std::vector<double>(nb));
  for (std::size_t i = 0; i < na; ++i)
    for (std::size_t j = 0; j < nb; ++j) {
      cell_mean[i][j] = mean(c.y[i][j]);
      a_mean[i] += cell_mean[i][j] / static_cast<double>(nb);
      b_mean[j] += cell_mean[i][j] / static_cast<double>(na);
    }
  // Montgomery eqs. 5.6-5.10: SS_A = b r sum (ybar_i - ybar)^2, SS_B = a r sum (ybar_j - ybar)^2,
  // SS_cells = r sum (ybar_ij - ybar)^2, SS_AB = SS_cells - SS_A - SS_B, SS_E = SS_T - SS_cells.
  double ss_a = 0, ss_b = 0, ss_cells = 0, ss_total = 0;
  for (std::size_t i = 0; i < na; ++i) ss_a += static_cast<double>(nb) * r * (a_mean[i] - grand) * (a_mean[i] - grand);
  for (std::size_t j = 0; j < nb; ++j) ss_b += static_cast<double>(na) * r * (b_mean[j] - grand) * (b_mean[j] - grand);
  for (std::size_t i = 0; i < na; ++i)
    for (std::size_t j = 0; j < nb; ++j) ss_cells += r * (cell_mean[i][j] - grand) * (cell_mean[i][j] - grand);
  for (double v : y) ss_total += (v - grand) * (v - grand);

  const int dof_a = static_cast<int>(na) - 1, dof_b = static_cast<int>(nb) - 1;
  AnovaTable t;
  t.rows.push_back(make_row("A", ss_a, dof_a));
  t.rows.push_back(make_row("B", ss_b, dof_b));
  if (c.replicates > 1) {
    // Differences of sums can come out a round-off below zero for exact data: clamp at 0.
    t.rows.push_back(make_row("AB", std::max(0.0, ss_cells - ss_a - ss_b), dof_a * dof_b));
    t.rows.push_back(make_row("Error", std::max(0.0, ss_total - ss_cells), static_cast<int>(na * nb) * (c.replicates - 1)));
  } else {
    // Tukey's non-additivity, an equivalent form of Montgomery eq. 5.44:
    // SS_N = [sum_ij y_ij (ybar_i - ybar)(ybar_j - ybar)]^2 / [sum_i (ybar_i - ybar)^2 sum_j (ybar_j - ybar)^2],
    // with 1 dof; the remainder SS_E = SS_T - SS_A - SS_B - SS_N has (a-1)(b-1) - 1.
    double cross = 0, dev_a = 0, dev_b = 0;
    for (std::size_t i = 0; i < na; ++i)
      for (std::size_t j = 0; j < nb; ++j) cross += c.y[i][j][0] * (a_mean[i] - grand) * (b_mean[j] - grand);
    for (double m : a_mean) dev_a += (m - grand) * (m - grand);
    for (double m : b_mean) dev_b += (m - grand) * (m - grand);
    const double ss_n = dev_a > 0 && dev_b > 0 ? cross * cross / (dev_a * dev_b) : 0.0;
    const double ss_resid = ss_total - ss_a - ss_b;
    t.rows.push_back(make_row("Tukey non-additivity", ss_n, 1));
    t.rows.push_back(make_row("Error", std::max(0.0, ss_resid - ss_n), dof_a * dof_b - 1));
  }
  t.rows.push_back(make_row("Total", ss_total, static_cast<int>(y.size()) - 1));
  const AnovaRow error = t.rows[3];
  for (std::size_t k = 0; k < 3; ++k) set_f_test(t.rows[k], error);
  return t;
}

std::vector<std::pair<double, double>> main_effect(const std::vector<double>& level_of_obs, const std::vector<double>& y) {
  if (level_of_obs.size() != y.size()) throw ParameterError("main effect data", "levels and responses differ in length");
  const std::vector<double> levels = distinct_levels(level_of_obs);
  std::vector<std::pair<double, double>> out;
  for (double level : levels) {
    double sum = 0;
    int count = 0;
    for (std::size_t k = 0; k < y.size(); ++k)
      if (same_level(level_of_obs[k], level)) {
        sum += y[k];
        ++count;
      }
    out.emplace_back(level, sum / count);
  }
  return out;
}

double f_distribution_sf(double f, double d1, double d2) {
  if (std::isnan(f) || !(d1 > 0) || !(d2 > 0)) return NAN;
  if (f <= 0) return 1.0;
  if (std::isinf(f)) return 0.0;
  return regularized_incomplete_beta(d2 / (d2 + d1 * f), 0.5 * d2, 0.5 * d1);
}

}  // namespace grancal::calibration
