#include "grancal/calibration/answer.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <nlopt.hpp>

#include "grancal/calibration/anova.hpp"
#include "grancal/calibration/design.hpp"
#include "grancal/calibration/gaussian_process.hpp"
#include "grancal/core/error.hpp"

namespace grancal::calibration {
namespace {

using nlohmann::json;

constexpr std::size_t max_grid_points = 200000;  // the region grid is thinned beyond this
constexpr std::size_t max_listed_points = 2000;  // acceptable points written out

bool same_value(double a, double b) { return std::fabs(a - b) <= 1e-9 * std::max({1.0, std::fabs(a), std::fabs(b)}); }

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

// The validated inputs, with the defaults filled in.
struct Problem {
  std::size_t dims = 0;
  std::vector<std::string> names;
  std::vector<std::pair<double, double>> bounds;
  std::vector<double> weights;
  std::vector<double> scales;  // per measurement: u_c, or 1 when no uncertainties were given
  json notes = json::array();
};

void validate_observations(const std::vector<Observation>& obs) {
  if (obs.empty()) throw ParameterError("observations", "need at least one simulated run");
  const std::size_t dims = obs.front().params.size();
  if (dims == 0) throw ParameterError("observations", "need at least one parameter per run");
  for (const Observation& o : obs) {
    if (o.params.size() != dims)
      throw ParameterError("observation of run " + std::to_string(o.run),
                           fmt::format("has {} parameters, expected {}", o.params.size(), dims));
    const bool finite = std::all_of(o.params.begin(), o.params.end(), [](double v) { return std::isfinite(v); });
    if (!finite || !std::isfinite(o.condition) || !std::isfinite(o.angle))
      throw ParameterError("observation of run " + std::to_string(o.run), "has a non-finite value");
    require_non_negative("angle_stderr of run " + std::to_string(o.run), o.angle_stderr);
  }
}

std::vector<double> measurement_scales(const std::vector<Measurement>& meas, json& notes) {
  if (meas.empty()) throw ParameterError("measurements", "need at least one measured angle");
  int zero = 0;
  for (const Measurement& m : meas) {
    if (!std::isfinite(m.condition) || !std::isfinite(m.angle))
      throw ParameterError("measurement", fmt::format("non-finite value at condition {}", m.condition));
    require_non_negative(fmt::format("uncertainty of the measurement at condition {}", m.condition), m.uncertainty);
    if (m.uncertainty == 0) ++zero;
  }
  if (zero > 0 && zero < static_cast<int>(meas.size()))
    throw ParameterError("measurement uncertainties", "give an uncertainty for every measurement or for none");
  std::vector<double> scales;
  for (const Measurement& m : meas) scales.push_back(zero > 0 ? 1.0 : m.uncertainty);
  if (zero > 0) notes.push_back("no measurement uncertainties given: objective is the plain squared error (deg^2)");
  return scales;
}

std::vector<std::pair<double, double>> parameter_bounds(const std::vector<Observation>& obs, const AnswerOptions& opt,
                                                        std::size_t dims) {
  if (!opt.bounds.empty()) {
    if (opt.bounds.size() != dims)
      throw ParameterError("bounds", fmt::format("{} given for {} parameters", opt.bounds.size(), dims));
    for (const auto& [lo, hi] : opt.bounds)
      if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
        throw ParameterError("bounds", fmt::format("need finite lo < hi, got [{}, {}]", lo, hi));
    return opt.bounds;
  }
  std::vector<std::pair<double, double>> b(dims, {std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()});
  for (const Observation& o : obs)
    for (std::size_t k = 0; k < dims; ++k) {
      b[k].first = std::min(b[k].first, o.params[k]);
      b[k].second = std::max(b[k].second, o.params[k]);
    }
  for (std::size_t k = 0; k < dims; ++k)
    if (!(b[k].first < b[k].second))
      throw ParameterError("bounds", fmt::format("parameter {} takes a single value in the runs: give bounds", k));
  return b;
}

Problem validate(const std::vector<Observation>& obs, const std::vector<Measurement>& meas, const AnswerOptions& opt) {
  validate_observations(obs);
  Problem p;
  p.dims = obs.front().params.size();
  p.scales = measurement_scales(meas, p.notes);
  require_positive("coverage_sigma", opt.coverage_sigma);
  if (opt.region_grid < 2) throw ParameterError("region_grid", opt.region_grid, "at least 2");
  p.names = opt.parameter_names;
  if (p.names.empty())
    for (std::size_t k = 0; k < p.dims; ++k) p.names.push_back(fmt::format("p{}", k));
  if (p.names.size() != p.dims)
    throw ParameterError("parameter_names", fmt::format("{} names for {} parameters", p.names.size(), p.dims));
  p.bounds = parameter_bounds(obs, opt, p.dims);
  p.weights = opt.weights.empty() ? std::vector<double>(meas.size(), 1.0) : opt.weights;
  if (p.weights.size() != meas.size())
    throw ParameterError("weights", fmt::format("{} weights for {} measurements", p.weights.size(), meas.size()));
  double total = 0;
  for (double w : p.weights) {
    require_non_negative("weight", w);
    total += w;
  }
  if (!(total > 0)) throw ParameterError("weights", "at least one weight must be positive");
  double lo = obs.front().condition, hi = lo;
  for (const Observation& o : obs) lo = std::min(lo, o.condition), hi = std::max(hi, o.condition);
  for (const Measurement& m : meas)
    if (m.condition < lo - 1e-9 * std::fabs(lo) || m.condition > hi + 1e-9 * std::fabs(hi))
      p.notes.push_back(fmt::format("measurement at condition {} lies outside the simulated conditions [{}, {}]: "
                                    "the surrogate extrapolates",
                                    m.condition, lo, hi));
  return p;
}

json params_json(const Problem& p, const std::vector<double>& values) {
  json j = json::object();
  for (std::size_t k = 0; k < p.dims; ++k) j[p.names[k]] = values[k];
  return j;
}

// The surrogate: ONE Gaussian process over (params..., condition) jointly rather than one per
// condition. The angle varies smoothly with drum speed, so the joint GP pools all runs (125
// rather than 25 per fit for the thesis design), learns through its ARD length scale how
// strongly the speed matters, predicts at speeds that were measured but not simulated, and
// gives one consistent variance for the acceptance test. A learned homoscedastic noise term
// (added to each run's angle_stderr^2) absorbs DEM scatter the standard errors miss, so the
// GP smooths rather than chases noise; Matern 5/2 keeps it flexible enough for the sharp
// change at low sliding friction.
GaussianProcess fit_surrogate(const std::vector<Observation>& obs, std::size_t dims) {
  const auto n = static_cast<Eigen::Index>(obs.size());
  const auto d = static_cast<Eigen::Index>(dims);
  Eigen::MatrixXd X(n, d + 1);
  Eigen::VectorXd y(n), noise(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Observation& o = obs[static_cast<std::size_t>(i)];
    for (Eigen::Index k = 0; k < d; ++k) X(i, k) = o.params[static_cast<std::size_t>(k)];
    X(i, d) = o.condition;
    y(i) = o.angle;
    noise(i) = o.angle_stderr * o.angle_stderr;
  }
  GpOptions options;
  options.learn_noise = true;
  options.restarts = 3;
  options.seed = 11;
  GaussianProcess gp(options);
  gp.fit(X, y, noise);
  return gp;
}

Eigen::VectorXd surrogate_input(const std::vector<double>& params, double condition) {
  Eigen::VectorXd x(static_cast<Eigen::Index>(params.size()) + 1);
  for (std::size_t k = 0; k < params.size(); ++k) x(static_cast<Eigen::Index>(k)) = params[k];
  x(x.size() - 1) = condition;
  return x;
}

json surrogate_quality(const GaussianProcess& gp, const std::vector<Observation>& obs, const Problem& p) {
  const std::vector<GpPrediction> loo = gp.leave_one_out();
  double sum2 = 0, max_abs = 0, z2 = 0;
  int within = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const double e = loo[i].mean - obs[i].angle;
    sum2 += e * e;
    max_abs = std::max(max_abs, std::fabs(e));
    z2 += e * e / loo[i].variance;
    if (std::fabs(e) <= 2.0 * std::sqrt(loo[i].variance)) ++within;
  }
  const double n = static_cast<double>(obs.size());
  const GpHyperparameters h = gp.hyperparameters();
  json lengths = json::object();
  for (std::size_t k = 0; k < p.dims; ++k) lengths[p.names[k]] = h.length_scales[k];
  lengths["condition"] = h.length_scales[p.dims];
  return {{"kind", "joint Gaussian process over (parameters, condition), Matern 5/2 ARD"},
          {"points", obs.size()},
          {"loo_rmse", std::sqrt(sum2 / n)},
          {"loo_max_abs_error", max_abs},
          {"loo_mean_z2", z2 / n},
          {"loo_within_2sd", within / n},
          {"hyperparameters",
           {{"length_scales", lengths}, {"signal_sd", std::sqrt(h.signal_variance)}, {"noise_sd", std::sqrt(h.noise_variance)}}}};
}

// Table 7 of the thesis: for each measured condition, the simulated run closest to it.
json per_condition_best(const std::vector<Observation>& obs, const std::vector<Measurement>& meas, const Problem& p) {
  json rows = json::array();
  for (const Measurement& m : meas) {
    const Observation* best = nullptr;
    for (const Observation& o : obs)
      if (same_value(o.condition, m.condition) &&
          (best == nullptr || std::fabs(o.angle - m.angle) < std::fabs(best->angle - m.angle)))
        best = &o;
    json row = {{"condition", m.condition}, {"measured", m.angle}};
    if (best != nullptr) {
      row["run"] = best->run;
      row["params"] = params_json(p, best->params);
      row["simulated"] = best->angle;
      row["simulated_stderr"] = best->angle_stderr;
      row["error"] = best->angle - m.angle;
    } else {
      row["run"] = nullptr;
      row["note"] = "no simulated run at this condition";
    }
    rows.push_back(row);
  }
  return rows;
}

// Objective of the answer: sum_c w_c ((mu_c(theta) - m_c) / u_c)^2, surrogate means only.
double weighted_objective(const GaussianProcess& gp, const std::vector<Measurement>& meas, const Problem& p,
                          const std::vector<double>& params) {
  double j = 0;
  for (std::size_t c = 0; c < meas.size(); ++c) {
    const double z = (gp.predict_mean(surrogate_input(params, meas[c].condition)) - meas[c].angle) / p.scales[c];
    j += p.weights[c] * z * z;
  }
  return j;
}

// Agreement with every measurement: |mu_c - m_c| <= k sqrt(u_c^2 + var_c).
bool agrees_everywhere(const GaussianProcess& gp, const std::vector<Measurement>& meas, const std::vector<double>& params,
                       double k) {
  for (const Measurement& m : meas) {
    const GpPrediction pr = gp.predict(surrogate_input(params, m.condition));
    if (std::fabs(pr.mean - m.angle) > k * std::sqrt(m.uncertainty * m.uncertainty + pr.variance)) return false;
  }
  return true;
}

std::vector<DesignPoint> region_grid(const Problem& p, int per_axis, json& notes) {
  int g = per_axis;
  while (g > 2 && std::pow(static_cast<double>(g), static_cast<double>(p.dims)) > static_cast<double>(max_grid_points)) --g;
  if (g != per_axis) notes.push_back(fmt::format("region grid thinned to {} points per parameter", g));
  std::vector<Factor> factors(p.dims);
  for (std::size_t k = 0; k < p.dims; ++k) {
    factors[k].key = p.names[k];
    for (int i = 0; i < g; ++i)
      factors[k].levels.push_back(p.bounds[k].first + (p.bounds[k].second - p.bounds[k].first) * i / (g - 1));
  }
  return full_factorial(factors);
}

struct GridScan {
  std::vector<double> best_params;
  double best_objective = std::numeric_limits<double>::infinity();
  std::vector<const DesignPoint*> acceptable;
  std::size_t size = 0;
};

GridScan scan(const GaussianProcess& gp, const std::vector<Measurement>& meas, const Problem& p,
              const std::vector<DesignPoint>& grid, double k) {
  GridScan s;
  s.size = grid.size();
  for (const DesignPoint& point : grid) {
    const double j = weighted_objective(gp, meas, p, point.values);
    if (j < s.best_objective) {
      s.best_objective = j;
      s.best_params = point.values;
    }
    if (agrees_everywhere(gp, meas, point.values, k)) s.acceptable.push_back(&point);
  }
  return s;
}

// Local refinement of the grid minimiser (bounded BOBYQA on the surrogate objective).
std::vector<double> polish(const GaussianProcess& gp, const std::vector<Measurement>& meas, const Problem& p,
                           std::vector<double> start) {
  struct Context {
    const GaussianProcess* gp;
    const std::vector<Measurement>* meas;
    const Problem* p;
  } context{&gp, &meas, &p};
  auto f = [](unsigned n, const double* x, double*, void* data) {
    const auto* c = static_cast<const Context*>(data);
    return weighted_objective(*c->gp, *c->meas, *c->p, std::vector<double>(x, x + n));
  };
  nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(p.dims));
  std::vector<double> lo, hi;
  for (const auto& [l, h] : p.bounds) lo.push_back(l), hi.push_back(h);
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_min_objective(f, &context);
  opt.set_maxeval(500);
  opt.set_xtol_rel(1e-7);
  std::vector<double> x = start;
  double value = 0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    return start;
  }
  return weighted_objective(gp, meas, p, x) <= weighted_objective(gp, meas, p, start) ? x : start;
}

json nearest_simulated(const std::vector<Observation>& obs, const Problem& p, const std::vector<double>& params,
                       double condition) {
  const Observation* best = nullptr;
  double best_d = std::numeric_limits<double>::infinity();
  for (const Observation& o : obs) {
    if (!same_value(o.condition, condition)) continue;
    double d2 = 0;
    for (std::size_t k = 0; k < p.dims; ++k) {
      const double d = (o.params[k] - params[k]) / (p.bounds[k].second - p.bounds[k].first);
      d2 += d * d;
    }
    if (d2 < best_d) best_d = d2, best = &o;
  }
  if (best == nullptr) return nullptr;
  return {{"run", best->run}, {"params", params_json(p, best->params)}, {"simulated", best->angle},
          {"distance", std::sqrt(best_d)}};
}

json best_overall(const GaussianProcess& gp, const std::vector<Observation>& obs, const std::vector<Measurement>& meas,
                  const Problem& p, const std::vector<double>& best, double k) {
  json rows = json::array();
  double sum_w = 0, sum_we2 = 0;
  for (std::size_t c = 0; c < meas.size(); ++c) {
    const Measurement& m = meas[c];
    const GpPrediction pr = gp.predict(surrogate_input(best, m.condition));
    const double e = pr.mean - m.angle;
    sum_w += p.weights[c];
    sum_we2 += p.weights[c] * e * e;
    rows.push_back({{"condition", m.condition}, {"measured", m.angle}, {"uncertainty", m.uncertainty},
                    {"predicted", pr.mean}, {"predicted_sd", std::sqrt(pr.variance)},
                    {"within_uncertainty", std::fabs(e) <= k * std::sqrt(m.uncertainty * m.uncertainty + pr.variance)},
                    {"nearest_simulated", nearest_simulated(obs, p, best, m.condition)}});
  }
  return {{"params", params_json(p, best)},
          {"objective", weighted_objective(gp, meas, p, best)},
          {"weighted_error", std::sqrt(sum_we2 / sum_w)},
          {"per_condition", rows}};
}

json acceptable_region(const GridScan& s, const Problem& p, double k, bool contains_best) {
  json region = {{"coverage_sigma", k}, {"grid_points", s.size}, {"count", s.acceptable.size()},
                 {"fraction", static_cast<double>(s.acceptable.size()) / static_cast<double>(s.size)},
                 {"contains_best", contains_best}};
  json ranges = json::object();
  for (std::size_t d = 0; d < p.dims; ++d) {
    if (s.acceptable.empty()) {
      ranges[p.names[d]] = nullptr;
      continue;
    }
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const DesignPoint* pt : s.acceptable) lo = std::min(lo, pt->values[d]), hi = std::max(hi, pt->values[d]);
    ranges[p.names[d]] = {lo, hi};
  }
  region["ranges"] = ranges;
  json points = json::array();
  for (std::size_t i = 0; i < s.acceptable.size() && i < max_listed_points; ++i) points.push_back(s.acceptable[i]->values);
  region["points"] = points;
  region["points_truncated"] = s.acceptable.size() > max_listed_points;
  return region;
}

// Is `o` (the runs at one condition) a full factorial over distinct parameter levels with an
// equal number of replicates per cell? Returns the replicate count, 0 if not.
int factorial_replicates(const std::vector<const Observation*>& o, std::size_t dims,
                         std::vector<std::vector<double>>& levels) {
  levels.assign(dims, {});
  std::size_t cells = 1;
  for (std::size_t k = 0; k < dims; ++k) {
    std::vector<double> values;
    for (const Observation* x : o) values.push_back(x->params[k]);
    levels[k] = distinct_levels(values);
    if (levels[k].size() < 2) return 0;
    cells *= levels[k].size();
  }
  if (cells > o.size() || o.size() % cells != 0) return 0;
  std::vector<int> count(cells, 0);
  for (const Observation* x : o) {
    std::size_t index = 0;
    for (std::size_t k = 0; k < dims; ++k) {
      const auto& lv = levels[k];
      const auto it = std::find_if(lv.begin(), lv.end(), [&](double l) { return same_value(l, x->params[k]); });
      index = index * lv.size() + static_cast<std::size_t>(it - lv.begin());
    }
    ++count[index];
  }
  const int r = count.front();
  return std::all_of(count.begin(), count.end(), [r](int c) { return c == r; }) ? r : 0;
}

json anova_json(const AnovaTable& t) {
  json rows = json::array();
  for (const AnovaRow& r : t.rows)
    rows.push_back({{"source", r.source}, {"sum_squares", r.sum_squares}, {"dof", r.dof},
                    {"mean_square", number(r.mean_square)}, {"f", number(r.f)}, {"p", number(r.p)}});
  return rows;
}

json factorial_analysis(const std::vector<Observation>& obs, const Problem& p) {
  std::vector<double> conditions;
  for (const Observation& o : obs) conditions.push_back(o.condition);
  json out = json::array();
  for (double c : distinct_levels(conditions)) {
    std::vector<const Observation*> at;
    for (const Observation& o : obs)
      if (same_value(o.condition, c)) at.push_back(&o);
    std::vector<std::vector<double>> levels;
    const int r = factorial_replicates(at, p.dims, levels);
    if (r == 0) continue;
    std::vector<double> y;
    std::vector<std::vector<double>> x(p.dims);
    for (const Observation* o : at) {
      y.push_back(o->angle);
      for (std::size_t k = 0; k < p.dims; ++k) x[k].push_back(o->params[k]);
    }
    json effects = json::object();
    for (std::size_t k = 0; k < p.dims; ++k) {
      json e = json::array();
      for (const auto& [level, mean] : main_effect(x[k], y)) e.push_back({level, mean});
      effects[p.names[k]] = e;
    }
    json entry = {{"condition", c}, {"runs", at.size()}, {"replicates", r}, {"main_effects", effects}};
    if (p.dims == 2) {
      entry["anova"] = anova_json(two_factor_anova(x[0], x[1], y));
      entry["anova_factors"] = {{"A", p.names[0]}, {"B", p.names[1]}};
    }
    out.push_back(entry);
  }
  return out;
}

// Maps of the surrogate over the plane of two parameters, one per measurement: the predicted
// angle and the misfit z = (mu - m) / sqrt(u^2 + var) on a map_grid x map_grid grid within
// the bounds (values in row-major order, the first parameter slowest). Null for dims != 2.
json surrogate_maps(const GaussianProcess& gp, const std::vector<Measurement>& meas, const Problem& p) {
  if (p.dims != 2) return nullptr;
  constexpr int map_grid = 25;
  std::vector<std::vector<double>> axes(2);
  for (std::size_t k = 0; k < 2; ++k)
    for (int i = 0; i < map_grid; ++i)
      axes[k].push_back(p.bounds[k].first + (p.bounds[k].second - p.bounds[k].first) * i / (map_grid - 1));
  json per = json::array();
  for (std::size_t c = 0; c < meas.size(); ++c) {
    std::vector<double> predicted, misfit;
    for (double a : axes[0])
      for (double b : axes[1]) {
        const GpPrediction pr = gp.predict(surrogate_input({a, b}, meas[c].condition));
        predicted.push_back(pr.mean);
        misfit.push_back((pr.mean - meas[c].angle) / std::sqrt(p.scales[c] * p.scales[c] + pr.variance));
      }
    per.push_back({{"condition", meas[c].condition}, {"measured", meas[c].angle}, {"predicted", predicted}, {"misfit", misfit}});
  }
  return {{"parameters", p.names}, {"axes", {{p.names[0], axes[0]}, {p.names[1], axes[1]}}},
          {"order", "first parameter slowest"}, {"per_condition", per}};
}

}  // namespace

nlohmann::json analyse(const std::vector<Observation>& obs, const std::vector<Measurement>& meas,
                       const AnswerOptions& opt) {
  Problem p = validate(obs, meas, opt);
  const GaussianProcess gp = fit_surrogate(obs, p.dims);
  const std::vector<DesignPoint> grid = region_grid(p, opt.region_grid, p.notes);
  const GridScan s = scan(gp, meas, p, grid, opt.coverage_sigma);
  const std::vector<double> best = polish(gp, meas, p, s.best_params);
  const bool best_agrees = agrees_everywhere(gp, meas, best, opt.coverage_sigma);

  json answer;
  answer["parameters"] = p.names;
  answer["per_condition_best"] = per_condition_best(obs, meas, p);
  answer["best_overall"] = best_overall(gp, obs, meas, p, best, opt.coverage_sigma);
  answer["surrogate"] = surrogate_quality(gp, obs, p);
  answer["acceptable_region"] = acceptable_region(s, p, opt.coverage_sigma, best_agrees);
  if (s.acceptable.empty())
    p.notes.push_back(fmt::format("no parameter set agrees with every measurement within {} sigma; best_overall is "
                                  "the closest compromise",
                                  opt.coverage_sigma));
  answer["factorial"] = factorial_analysis(obs, p);
  answer["maps"] = surrogate_maps(gp, meas, p);
  answer["notes"] = p.notes;
  return answer;
}

}  // namespace grancal::calibration
