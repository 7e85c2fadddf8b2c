#include "grancal/calibration/posterior.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <nlopt.hpp>
#include <numeric>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/random.hpp"

namespace grancal::calibration {
namespace {

using nlohmann::json;
constexpr double neg_inf = -std::numeric_limits<double>::infinity();

double gaussian_log_density(const Eigen::VectorXd& r, const Eigen::MatrixXd& sigma) {
  const Eigen::LLT<Eigen::MatrixXd> llt(sigma);
  if (llt.info() != Eigen::Success) return neg_inf;
  const Eigen::VectorXd z = llt.matrixL().solve(r);
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
  return -0.5 * z.squaredNorm() - 0.5 * log_det - 0.5 * static_cast<double>(r.size()) * std::log(2 * pi);
}

int nodes_per_axis(int wanted, std::size_t dims, int max_nodes) {
  int g = std::max(2, wanted);
  while (g > 2 && std::pow(static_cast<double>(g), static_cast<double>(dims)) > max_nodes) --g;
  return g;
}

// Grid index -> per-axis indices (first parameter slowest, as full_factorial).
std::vector<std::size_t> unravel(std::size_t index, const std::vector<std::vector<double>>& axes) {
  std::vector<std::size_t> out(axes.size());
  for (std::size_t k = axes.size(); k-- > 0;) {
    out[k] = index % axes[k].size();
    index /= axes[k].size();
  }
  return out;
}

// Hull of the highest-density nodes of a 1-D density holding `level` of its mass, as cell edges.
std::pair<double, double> hpd_interval(const std::vector<double>& axis, const std::vector<double>& mass, double level,
                                       std::pair<double, double> bounds) {
  std::vector<std::size_t> order(axis.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return mass[a] > mass[b]; });
  double sum = 0;
  std::size_t lo = axis.size(), hi = 0;
  for (std::size_t i : order) {
    lo = std::min(lo, i), hi = std::max(hi, i);
    sum += mass[i];
    if (sum >= level) break;
  }
  const double half = axis.size() > 1 ? 0.5 * (axis[1] - axis[0]) : 0.0;
  return {std::max(bounds.first, axis[lo] - half), std::min(bounds.second, axis[hi] + half)};
}

// The posterior-sample curves written to JSON: this many draws, each at this many conditions.
constexpr std::size_t kPredictedSamples = 20;
constexpr std::size_t kPredictedConditions = 25;

// `n` evenly spaced conditions over [min, max] of the measured ones, with the measured ones
// themselves added (sorted, distinct), so each curve passes through every measured speed.
std::vector<double> condition_grid(const std::vector<double>& measured, std::size_t n) {
  if (measured.empty()) return {};
  const auto [lo, hi] = std::minmax_element(measured.begin(), measured.end());
  std::vector<double> out(measured.begin(), measured.end());
  if (*hi > *lo)
    for (std::size_t i = 0; i < n; ++i) out.push_back(*lo + (*hi - *lo) * static_cast<double>(i) / static_cast<double>(n - 1));
  std::sort(out.begin(), out.end());
  out.erase(std::unique(out.begin(), out.end(), [](double a, double b) { return std::abs(a - b) <= 1e-12 * std::max(1.0, std::abs(a)); }),
            out.end());
  return out;
}

}  // namespace

Posterior::Posterior(const RegimeSurrogate& surrogate, std::vector<MeasuredValue> measurements, PosteriorOptions options)
    : surrogate_(surrogate), meas_(std::move(measurements)), options_(std::move(options)) {
  const std::size_t d = static_cast<std::size_t>(surrogate_.dimension());
  if (options_.bounds.size() != d)
    throw ParameterError("posterior bounds", fmt::format("{} given for {} parameters", options_.bounds.size(), d));
  for (const auto& [lo, hi] : options_.bounds)
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi)) throw ParameterError("posterior bounds", "need finite lo < hi");
  if (options_.names.empty())
    for (std::size_t k = 0; k < d; ++k) options_.names.push_back(fmt::format("p{}", k));
  if (options_.names.size() != d) throw ParameterError("posterior names", "one name per parameter expected");
  if (meas_.empty()) throw ParameterError("posterior", "needs at least one measurement");
  for (const MeasuredValue& m : meas_) {
    if (m.observable < 0 || m.observable >= surrogate_.observables())
      throw ParameterError("measurement", fmt::format("observable {} has no simulated values", m.observable));
    if (!std::isfinite(m.value) || !std::isfinite(m.condition)) throw ParameterError("measurement", "non-finite value");
    require_positive(fmt::format("uncertainty of the measurement at condition {}", m.condition), m.uncertainty);
    require_non_negative(fmt::format("weight of the measurement at condition {}", m.condition), m.weight);
  }
  meas_.erase(std::remove_if(meas_.begin(), meas_.end(), [](const MeasuredValue& m) { return m.weight == 0; }), meas_.end());
  if (meas_.empty()) throw ParameterError("posterior", "every measurement has weight 0");
  for (const MeasuredValue& m : meas_) {
    queries_.push_back({m.condition, m.observable});
    auto it = std::find(conditions_.begin(), conditions_.end(), m.condition);
    if (it == conditions_.end()) it = conditions_.insert(conditions_.end(), m.condition);
    condition_of_.push_back(static_cast<std::size_t>(it - conditions_.begin()));
  }
  if (conditions_.size() > 30) throw ParameterError("posterior", "at most 30 distinct conditions");

  const int g = nodes_per_axis(options_.grid, d, options_.max_nodes);
  std::size_t total = 1;
  for (std::size_t k = 0; k < d; ++k) {
    std::vector<double> axis;
    const auto [lo, hi] = options_.bounds[k];
    for (int i = 0; i < g; ++i) axis.push_back(lo + (hi - lo) * i / (g - 1));
    axes_.push_back(axis);
    total *= axis.size();
  }
  log_density_.resize(total);
  for (std::size_t i = 0; i < total; ++i) log_density_[i] = log_likelihood_unchecked(node(i));
  const double top = *std::max_element(log_density_.begin(), log_density_.end());
  if (!std::isfinite(top)) throw Error("posterior: the likelihood is zero or not finite at every grid node");
  mass_.resize(total);
  double sum = 0;
  for (std::size_t i = 0; i < total; ++i) sum += mass_[i] = std::exp(log_density_[i] - top);
  for (double& m : mass_) m /= sum;
  order_.resize(total);
  std::iota(order_.begin(), order_.end(), 0);
  std::stable_sort(order_.begin(), order_.end(), [&](std::size_t a, std::size_t b) { return log_density_[a] > log_density_[b]; });
  cumulative_.resize(total);
  double c = 0;
  for (std::size_t i = 0; i < total; ++i) cumulative_[i] = c += mass_[order_[i]];
  map_ = polish(node(order_.front()));
}

std::vector<double> Posterior::node(std::size_t index) const {
  const std::vector<std::size_t> ix = unravel(index, axes_);
  std::vector<double> out(ix.size());
  for (std::size_t k = 0; k < ix.size(); ++k) out[k] = axes_[k][ix[k]];
  return out;
}

double Posterior::log_likelihood_unchecked(const std::vector<double>& params) const {
  const BranchPrediction b = surrogate_.predict_branches(params, queries_);
  const auto n = static_cast<Eigen::Index>(meas_.size());
  // the regime of each condition: fixed where the classifier is sure, else both are tried
  const std::size_t conditions = conditions_.size();
  std::vector<double> p(conditions, 0.0);
  for (Eigen::Index i = 0; i < n; ++i) p[condition_of_[static_cast<std::size_t>(i)]] = b.slipping(i);
  std::vector<std::size_t> open;
  unsigned fixed = 0;
  double log_fixed = 0;
  for (std::size_t c = 0; c < conditions; ++c) {
    if (p[c] < 1e-9) log_fixed += std::log1p(-p[c]);
    else if (p[c] > 1 - 1e-9) fixed |= 1u << c, log_fixed += std::log(p[c]);
    else open.push_back(c);
  }
  if (open.size() > max_open_conditions) return log_likelihood_moments(params);
  double best = neg_inf;
  std::vector<double> terms;
  for (unsigned pattern = 0; pattern < (1u << open.size()); ++pattern) {
    unsigned regimes = fixed;
    double log_w = log_fixed;
    for (std::size_t k = 0; k < open.size(); ++k) {
      const bool slips = (pattern >> k) & 1u;
      if (slips) regimes |= 1u << open[k];
      log_w += slips ? std::log(p[open[k]]) : std::log1p(-p[open[k]]);
    }
    Eigen::MatrixXd sigma(n, n);
    Eigen::VectorXd r(n);
    for (Eigen::Index i = 0; i < n; ++i) {
      const int ri = (regimes >> condition_of_[static_cast<std::size_t>(i)]) & 1u;
      const MeasuredValue& m = meas_[static_cast<std::size_t>(i)];
      r(i) = m.value - b.mean[ri](i);
      for (Eigen::Index j = 0; j < n; ++j) {
        const int rj = (regimes >> condition_of_[static_cast<std::size_t>(j)]) & 1u;
        sigma(i, j) = ri == rj ? b.covariance[ri](i, j) : 0.0;  // the two regimes' surrogates are independent
      }
      sigma(i, i) += b.nugget[ri](i) + m.uncertainty * m.uncertainty / m.weight;
    }
    const double l = gaussian_log_density(r, sigma) + log_w;
    terms.push_back(l);
    best = std::max(best, l);
  }
  if (!std::isfinite(best)) return neg_inf;
  double sum = 0;
  for (double t : terms) sum += std::exp(t - best);
  return best + std::log(sum);
}

// The moment-matched Gaussian of the mixture (SurrogatePrediction), for many unsure conditions.
double Posterior::log_likelihood_moments(const std::vector<double>& params) const {
  const SurrogatePrediction p = surrogate_.predict(params, queries_);
  Eigen::MatrixXd sigma = p.covariance;
  Eigen::VectorXd r(static_cast<Eigen::Index>(meas_.size()));
  for (Eigen::Index i = 0; i < r.size(); ++i) {
    const MeasuredValue& m = meas_[static_cast<std::size_t>(i)];
    r(i) = m.value - p.mean(i);
    sigma(i, i) += p.nugget(i) + m.uncertainty * m.uncertainty / m.weight;
  }
  return gaussian_log_density(r, sigma);
}

double Posterior::log_likelihood(const std::vector<double>& params) const {
  if (params.size() != options_.bounds.size()) throw ParameterError("posterior point", "wrong number of parameters");
  for (std::size_t k = 0; k < params.size(); ++k)
    if (!(params[k] >= options_.bounds[k].first && params[k] <= options_.bounds[k].second)) return neg_inf;
  return log_likelihood_unchecked(params);
}

std::vector<double> Posterior::polish(std::vector<double> start) const {
  const auto d = static_cast<unsigned>(start.size());
  auto f = [](unsigned n, const double* x, double*, void* data) {
    const double l = static_cast<const Posterior*>(data)->log_likelihood(std::vector<double>(x, x + n));
    return std::isfinite(l) ? l : -1e300;
  };
  nlopt::opt opt(nlopt::LN_BOBYQA, d);
  std::vector<double> lo, hi;
  for (std::size_t k = 0; k < d; ++k) {
    // within one cell of the best node: the grid found the mode, the search refines it
    const double step = axes_[k][1] - axes_[k][0];
    lo.push_back(std::max(options_.bounds[k].first, start[k] - step));
    hi.push_back(std::min(options_.bounds[k].second, start[k] + step));
  }
  opt.set_lower_bounds(lo);
  opt.set_upper_bounds(hi);
  opt.set_max_objective(f, const_cast<Posterior*>(this));
  opt.set_maxeval(200);
  opt.set_xtol_rel(1e-6);
  std::vector<double> x = start;
  double value = 0;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    return start;
  }
  return log_likelihood(x) >= log_likelihood(start) ? x : start;
}

double Posterior::credibility(const std::vector<double>& params) const {
  const double l = log_likelihood(params);
  if (!std::isfinite(l)) return 1.0;
  // nodes denser than the point: a prefix of order_
  const auto it = std::partition_point(order_.begin(), order_.end(), [&](std::size_t i) { return log_density_[i] > l; });
  const auto count = static_cast<std::size_t>(it - order_.begin());
  return count == 0 ? 0.0 : std::min(1.0, cumulative_[count - 1]);
}

std::vector<bool> Posterior::region(double level) const {
  std::vector<bool> in(mass_.size(), false);
  for (std::size_t i = 0; i < order_.size(); ++i) {
    in[order_[i]] = true;
    if (cumulative_[i] >= level) break;
  }
  return in;
}

Marginal Posterior::marginal(std::size_t k) const {
  Marginal m;
  m.axis = axes_.at(k);
  std::vector<double> mass(m.axis.size(), 0.0);
  for (std::size_t i = 0; i < mass_.size(); ++i) mass[unravel(i, axes_)[k]] += mass_[i];
  const double step = m.axis[1] - m.axis[0];
  for (std::size_t i = 0; i < mass.size(); ++i) {
    m.density.push_back(mass[i] / step);
    m.mean += mass[i] * m.axis[i];
  }
  double var = 0;
  for (std::size_t i = 0; i < mass.size(); ++i) var += mass[i] * (m.axis[i] - m.mean) * (m.axis[i] - m.mean);
  m.sd = std::sqrt(var + step * step / 12.0);  // + the spread within a cell
  m.hpd68 = hpd_interval(m.axis, mass, 0.68, options_.bounds[k]);
  m.hpd95 = hpd_interval(m.axis, mass, 0.95, options_.bounds[k]);
  return m;
}

Eigen::VectorXd Posterior::mean() const {
  Eigen::VectorXd mu = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(axes_.size()));
  for (std::size_t i = 0; i < mass_.size(); ++i) mu += mass_[i] * Eigen::Map<const Eigen::VectorXd>(node(i).data(), mu.size());
  return mu;
}

Eigen::MatrixXd Posterior::correlation() const {
  const auto d = static_cast<Eigen::Index>(axes_.size());
  const Eigen::VectorXd mu = mean();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(d, d);
  for (std::size_t i = 0; i < mass_.size(); ++i) {
    const std::vector<double> x = node(i);
    const Eigen::VectorXd e = Eigen::Map<const Eigen::VectorXd>(x.data(), d) - mu;
    cov += mass_[i] * e * e.transpose();
  }
  for (Eigen::Index k = 0; k < d; ++k) {  // + the spread within a cell, so a pinned parameter keeps a finite sd
    const double step = axes_[static_cast<std::size_t>(k)][1] - axes_[static_cast<std::size_t>(k)][0];
    cov(k, k) += step * step / 12.0;
  }
  const Eigen::VectorXd sd = cov.diagonal().cwiseSqrt();
  return cov.cwiseQuotient(sd * sd.transpose());
}

std::vector<std::vector<double>> Posterior::samples(int n, std::uint64_t seed) const {
  Random rng(seed);
  std::vector<double> cdf(mass_.size());
  std::partial_sum(mass_.begin(), mass_.end(), cdf.begin());
  std::vector<std::vector<double>> out;
  for (int s = 0; s < n; ++s) {
    const double u = rng.uniform() * cdf.back();
    const auto i = static_cast<std::size_t>(std::lower_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
    std::vector<double> x = node(std::min(i, mass_.size() - 1));
    for (std::size_t k = 0; k < x.size(); ++k) {
      const double half = 0.5 * (axes_[k][1] - axes_[k][0]);
      x[k] = std::clamp(x[k] + rng.uniform(-half, half), options_.bounds[k].first, options_.bounds[k].second);
    }
    out.push_back(std::move(x));
  }
  return out;
}

json Posterior::to_json(const std::vector<std::string>& observable_names) const {
  const std::size_t d = axes_.size();
  auto named = [&](const std::vector<double>& v) {
    json j = json::object();
    for (std::size_t k = 0; k < d; ++k) j[options_.names[k]] = v[k];
    return j;
  };
  json out;
  json prior = json::object();
  for (std::size_t k = 0; k < d; ++k) prior[options_.names[k]] = {{"kind", "uniform"}, {"bounds", {options_.bounds[k].first, options_.bounds[k].second}}};
  out["prior"] = prior;
  out["likelihood"] = "m ~ N(surrogate mean, surrogate covariance over the conditions + diag(simulation scatter + u^2/w))";

  const SurrogatePrediction at_map = surrogate_.predict(map_, queries_);
  json per = json::array();
  for (std::size_t i = 0; i < meas_.size(); ++i) {
    const auto e = static_cast<Eigen::Index>(i);
    per.push_back({{"condition", meas_[i].condition}, {"observable", observable_names.at(static_cast<std::size_t>(meas_[i].observable))},
                   {"measured", meas_[i].value}, {"uncertainty", meas_[i].uncertainty}, {"predicted", at_map.mean(e)},
                   {"predicted_sd", std::sqrt(at_map.covariance(e, e))}, {"simulation_scatter_sd", std::sqrt(at_map.nugget(e))},
                   {"slip_probability", at_map.slipping(e)}});
  }
  out["map"] = {{"params", named(map_)}, {"log_likelihood", log_likelihood(map_)}, {"per_measurement", per}};

  json marginals = json::object();
  for (std::size_t k = 0; k < d; ++k) {
    const Marginal m = marginal(k);
    marginals[options_.names[k]] = {{"mean", m.mean}, {"sd", m.sd}, {"interval_68", {m.hpd68.first, m.hpd68.second}},
                                    {"interval_95", {m.hpd95.first, m.hpd95.second}}, {"axis", m.axis}, {"density", m.density}};
  }
  out["marginals"] = marginals;
  out["marginals_note"] = "intervals: the hull of the highest-density grid cells holding 68 / 95 % of the marginal";

  const Eigen::MatrixXd corr = correlation();
  json c = json::array();
  for (Eigen::Index i = 0; i < corr.rows(); ++i) {
    json row = json::array();
    for (Eigen::Index j = 0; j < corr.cols(); ++j) row.push_back(corr(i, j));
    c.push_back(row);
  }
  out["correlation"] = {{"parameters", options_.names}, {"matrix", c}};

  const std::vector<bool> in = region(0.95);
  const auto count = static_cast<std::size_t>(std::count(in.begin(), in.end(), true));
  json ranges = json::object();
  for (std::size_t k = 0; k < d; ++k) {
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (std::size_t i = 0; i < in.size(); ++i)
      if (in[i]) lo = std::min(lo, node(i)[k]), hi = std::max(hi, node(i)[k]);
    ranges[options_.names[k]] = {lo, hi};
  }
  out["region_95"] = {{"nodes", count}, {"share_of_box", static_cast<double>(count) / static_cast<double>(in.size())},
                      {"ranges", ranges}, {"contains_map", credibility(map_) <= 0.95}};

  json axes = json::object();
  for (std::size_t k = 0; k < d; ++k) axes[options_.names[k]] = axes_[k];
  std::vector<double> cred(mass_.size());
  for (std::size_t i = 0; i < order_.size(); ++i) cred[order_[i]] = i == 0 ? 0.0 : std::min(1.0, cumulative_[i - 1]);
  std::vector<double> logd(log_density_.size());
  const double top = log_density_[order_.front()];
  for (std::size_t i = 0; i < logd.size(); ++i) logd[i] = std::isfinite(log_density_[i]) ? log_density_[i] - top : -1e300;
  out["grid"] = {{"parameters", options_.names}, {"axes", axes}, {"order", "first parameter slowest"},
                 {"log_density", logd}, {"credibility", cred}};
  json s = json::array();
  const std::vector<std::vector<double>> draws = samples(options_.samples, options_.seed);
  for (const std::vector<double>& x : draws) s.push_back(x);
  out["samples"] = {{"parameters", options_.names}, {"points", s}};
  // What the first few draws predict for the first observable (the dynamic angle) over the
  // measured range of conditions: the spread of these curves is the posterior's spread of the
  // angle-against-speed curve (the report draws them). The surrogate's mean, not a noisy draw.
  const std::vector<double> grid = condition_grid(conditions_, kPredictedConditions);
  std::vector<Query> curve_queries;
  for (double condition : grid) curve_queries.push_back({condition, 0});
  json predicted = json::array();
  for (std::size_t i = 0; i < draws.size() && i < kPredictedSamples; ++i) {
    const SurrogatePrediction p = surrogate_.predict(draws[i], curve_queries);
    json curve = json::array();
    for (std::size_t q = 0; q < grid.size(); ++q) curve.push_back({{"condition", grid[q]}, {"predicted", p.mean(static_cast<Eigen::Index>(q))}});
    predicted.push_back(curve);
  }
  out["samples"]["predicted"] = predicted;
  out["samples"]["predicted_observable"] = observable_names.empty() ? std::string() : observable_names.front();
  return out;
}

double credibility_from_grid(const json& grid, const std::vector<double>& params) {
  const std::vector<std::string> names = grid.at("parameters").get<std::vector<std::string>>();
  if (params.size() != names.size())
    throw ParameterError("credibility point", fmt::format("{} values for {} parameters", params.size(), names.size()));
  std::vector<std::vector<double>> axes;
  for (const std::string& n : names) axes.push_back(grid.at("axes").at(n).get<std::vector<double>>());
  const std::vector<double> logd = grid.at("log_density").get<std::vector<double>>();
  std::size_t total = 1;
  for (const auto& a : axes) total *= a.size();
  if (logd.size() != total) throw ParameterError("posterior grid", "log_density does not match the axes");
  // multilinear interpolation of the log density
  std::vector<std::size_t> base(axes.size());
  std::vector<double> frac(axes.size());
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const std::vector<double>& a = axes[k];
    const double lo = a.front(), hi = a.back();
    if (!(params[k] >= lo - 1e-12 * std::max(1.0, std::fabs(lo)) && params[k] <= hi + 1e-12 * std::max(1.0, std::fabs(hi))))
      throw ParameterError("credibility point", fmt::format("{} = {} is outside the bounds [{}, {}]", names[k], params[k], lo, hi));
    const double t = (std::clamp(params[k], lo, hi) - lo) / (hi - lo) * static_cast<double>(a.size() - 1);
    base[k] = std::min(static_cast<std::size_t>(t), a.size() - 2);
    frac[k] = t - static_cast<double>(base[k]);
  }
  double l = 0;
  for (std::size_t corner = 0; corner < (std::size_t{1} << axes.size()); ++corner) {
    double w = 1;
    std::size_t index = 0;
    for (std::size_t k = 0; k < axes.size(); ++k) {
      const bool up = (corner >> k) & 1u;
      w *= up ? frac[k] : 1 - frac[k];
      index = index * axes[k].size() + base[k] + (up ? 1 : 0);
    }
    if (w > 0) l += w * logd[index];
  }
  double top = -std::numeric_limits<double>::infinity();
  for (double v : logd) top = std::max(top, v);
  double denser = 0, sum = 0;
  for (double v : logd) {
    const double m = std::exp(v - top);
    sum += m;
    if (v > l) denser += m;
  }
  return std::min(1.0, denser / sum);
}

}  // namespace grancal::calibration
