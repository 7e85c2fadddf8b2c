#include "grancal/calibration/surrogate.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "grancal/calibration/statistics.hpp"
#include "grancal/core/error.hpp"

namespace grancal::calibration {
namespace {

GpOptions branch_options(std::uint64_t seed) {
  GpOptions o;
  o.learn_noise = true;
  o.restarts = 2;
  o.max_evaluations = 250;
  o.seed = seed;
  return o;
}

// Mixture of the two regimes at one point: mean and variance (R&W-free: the law of total variance).
std::pair<double, double> mixture(double p, double m_s, double v_s, double m_r, double v_r) {
  const double mean = p * m_s + (1 - p) * m_r;
  const double d = m_s - m_r;
  return {mean, p * v_s + (1 - p) * v_r + p * (1 - p) * d * d};
}

}  // namespace

Eigen::VectorXd RegimeSurrogate::input(const std::vector<double>& params, double condition) const {
  if (static_cast<int>(params.size()) != dims_)
    throw ParameterError("surrogate query", fmt::format("{} parameters, expected {}", params.size(), dims_));
  Eigen::VectorXd x(dims_ + 1);
  for (int k = 0; k < dims_; ++k) x(k) = params[static_cast<std::size_t>(k)];
  x(dims_) = condition;
  return x;
}

void RegimeSurrogate::fit_branch(Branch& b, int observable, bool slipping, std::uint64_t seed) {
  b = Branch{};
  for (std::size_t i = 0; i < values_.size(); ++i)
    if (values_[i].observable == observable && values_[i].slipping == slipping) b.members.push_back(i);
  const double spread = models_[static_cast<std::size_t>(observable)].spread;
  if (static_cast<int>(b.members.size()) < min_regime_runs) {
    double sum = 0;
    int n = 0;
    for (std::size_t i = 0; i < values_.size(); ++i)
      if (values_[i].observable == observable && (b.members.empty() || values_[i].slipping == slipping)) sum += values_[i].value, ++n;
    b.constant_mean = n > 0 ? sum / n : 0.0;
    b.constant_variance = spread;
    return;
  }
  const auto n = static_cast<Eigen::Index>(b.members.size());
  Eigen::MatrixXd X(n, dims_ + 1);
  Eigen::VectorXd y(n), noise(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const SimulatedValue& v = values_[b.members[static_cast<std::size_t>(r)]];
    X.row(r) = input(v.params, v.condition).transpose();
    y(r) = v.value;
    noise(r) = v.standard_error * v.standard_error;
  }
  b.gp = GaussianProcess(branch_options(seed));
  b.gp.fit(X, y, noise);
  b.has_gp = true;
}

void RegimeSurrogate::fit_classifier(std::uint64_t seed) {
  classifier_members_.clear();
  int slipping = 0;
  for (std::size_t i = 0; i < values_.size(); ++i)
    if (values_[i].observable == 0) {
      classifier_members_.push_back(i);
      slipping += values_[i].slipping ? 1 : 0;
    }
  slipping_runs_ = slipping;
  has_classifier_ = slipping > 0 && slipping < static_cast<int>(classifier_members_.size());
  constant_slip_ = slipping > 0 ? 1.0 : 0.0;
  if (!has_classifier_) return;
  const auto n = static_cast<Eigen::Index>(classifier_members_.size());
  Eigen::MatrixXd X(n, dims_ + 1);
  Eigen::VectorXd y(n);
  for (Eigen::Index r = 0; r < n; ++r) {
    const SimulatedValue& v = values_[classifier_members_[static_cast<std::size_t>(r)]];
    X.row(r) = input(v.params, v.condition).transpose();
    y(r) = v.slipping ? 1.0 : -1.0;
  }
  Eigen::VectorXd range = X.colwise().maxCoeff() - X.colwise().minCoeff();
  for (Eigen::Index k = 0; k < range.size(); ++k) if (!(range(k) > 0)) range(k) = 1.0;
  // The linear trend: least squares of the labels on (1, inputs scaled to the unit cube),
  // with a small ridge on the slopes so that an input the runs do not vary stays harmless.
  trend_offset_ = X.colwise().minCoeff().transpose();
  trend_scale_ = range.transpose();
  Eigen::MatrixXd A(n, dims_ + 2);
  for (Eigen::Index r = 0; r < n; ++r) {
    A(r, 0) = 1.0;
    A.row(r).tail(dims_ + 1) = (X.row(r).transpose() - trend_offset_).cwiseQuotient(trend_scale_).transpose();
  }
  Eigen::MatrixXd normal = A.transpose() * A;
  normal.diagonal().tail(dims_ + 1).array() += 1e-3 * static_cast<double>(n);
  trend_ = normal.ldlt().solve(A.transpose() * y);
  const Eigen::VectorXd residual = y - A * trend_;
  // Isotropic length (the same share of every input's range), chosen from a few by the
  // marginal likelihood: with ARD the labels are "explained" by whichever input happens to
  // separate the few runs (a length of 0.02 in rolling friction for a step in sliding friction).
  const double var = std::max(0.1, (residual.array() - residual.mean()).square().sum() /
                                       static_cast<double>(std::max<Eigen::Index>(1, n - 1)));
  double best = -std::numeric_limits<double>::infinity();
  for (double share : {0.1, 0.15, 0.2, 0.3, 0.45, 0.7}) {
    GpHyperparameters h;
    for (Eigen::Index k = 0; k < range.size(); ++k) h.length_scales.push_back(share * range(k));
    h.signal_variance = var;
    h.noise_variance = 0.01 * var;
    GaussianProcess gp(branch_options(seed + 101));
    gp.fit(X, residual, Eigen::VectorXd::Zero(n), h);
    if (gp.log_marginal_likelihood() > best) best = gp.log_marginal_likelihood(), classifier_ = gp;
  }
}

void RegimeSurrogate::fit(const std::vector<SimulatedValue>& values, int observables, std::uint64_t seed) {
  if (values.empty()) throw ParameterError("surrogate", "needs at least one simulated value");
  if (observables < 1) throw ParameterError("surrogate observables", observables, "at least 1");
  dims_ = static_cast<int>(values.front().params.size());
  if (dims_ < 1) throw ParameterError("surrogate", "needs at least one parameter");
  for (const SimulatedValue& v : values) {
    if (static_cast<int>(v.params.size()) != dims_)
      throw ParameterError(fmt::format("simulated value of run {}", v.run), "has a different number of parameters");
    if (v.observable < 0 || v.observable >= observables)
      throw ParameterError(fmt::format("simulated value of run {}", v.run), fmt::format("observable {} unknown", v.observable));
    const bool finite = std::all_of(v.params.begin(), v.params.end(), [](double x) { return std::isfinite(x); });
    if (!finite || !std::isfinite(v.condition) || !std::isfinite(v.value) || !(v.standard_error >= 0))
      throw ParameterError(fmt::format("simulated value of run {}", v.run), "has a non-finite value or a negative standard error");
  }
  values_ = values;
  models_.assign(static_cast<std::size_t>(observables), Model{});
  for (int o = 0; o < observables; ++o) {
    double sum = 0, sum2 = 0;
    int n = 0;
    for (const SimulatedValue& v : values_)
      if (v.observable == o) sum += v.value, sum2 += v.value * v.value, ++n;
    const double mean = n > 0 ? sum / n : 0;
    // at least (1 deg)^2, so that a branch without a GP is never taken as certain
    models_[static_cast<std::size_t>(o)].spread = std::max(1.0, n > 1 ? (sum2 - n * mean * mean) / (n - 1) : 0.0);
  }
  fit_classifier(seed);
  for (int o = 0; o < observables; ++o) {
    Model& m = models_[static_cast<std::size_t>(o)];
    fit_branch(m.rolling, o, false, seed + 2 * static_cast<std::uint64_t>(o));
    fit_branch(m.slipping, o, true, seed + 2 * static_cast<std::uint64_t>(o) + 1);
  }
}

double RegimeSurrogate::classifier_trend(const Eigen::VectorXd& x) const {
  return trend_(0) + trend_.tail(dims_ + 1).dot((x - trend_offset_).cwiseQuotient(trend_scale_));
}

double RegimeSurrogate::slip_probability(const Eigen::VectorXd& x) const {
  if (!has_classifier_) return constant_slip_;
  const GpPrediction p = classifier_.predict(x);
  return normal_cdf((classifier_trend(x) + p.mean) / std::sqrt(p.variance + classifier_.hyperparameters().noise_variance + 1e-12));
}

BranchPrediction RegimeSurrogate::predict_branches(const std::vector<double>& params, const std::vector<Query>& queries) const {
  if (models_.empty()) throw Error("RegimeSurrogate::predict called before fit");
  const auto q = static_cast<Eigen::Index>(queries.size());
  BranchPrediction out;
  for (int r = 0; r < 2; ++r) {
    out.mean[r].setZero(q);
    out.covariance[r].setZero(q, q);
    out.nugget[r].setZero(q);
  }
  out.slipping.setZero(q);
  for (Eigen::Index i = 0; i < q; ++i) out.slipping(i) = slip_probability(input(params, queries[static_cast<std::size_t>(i)].condition));
  for (int o = 0; o < observables(); ++o) {
    std::vector<Eigen::Index> rows;
    for (Eigen::Index i = 0; i < q; ++i)
      if (queries[static_cast<std::size_t>(i)].observable == o) rows.push_back(i);
    if (rows.empty()) continue;
    const auto m = static_cast<Eigen::Index>(rows.size());
    Eigen::MatrixXd X(m, dims_ + 1);
    for (Eigen::Index r = 0; r < m; ++r)
      X.row(r) = input(params, queries[static_cast<std::size_t>(rows[static_cast<std::size_t>(r)])].condition).transpose();
    const Model& model = models_[static_cast<std::size_t>(o)];
    for (int regime = 0; regime < 2; ++regime) {
      const Branch& b = regime == 0 ? model.rolling : model.slipping;
      Eigen::VectorXd mean;
      Eigen::MatrixXd cov;
      double nugget = 0;
      if (b.has_gp) {
        GaussianProcess::Joint j = b.gp.predict_joint(X);
        mean = std::move(j.mean);
        cov = std::move(j.covariance);
        nugget = b.gp.hyperparameters().noise_variance;
      } else {
        mean = Eigen::VectorXd::Constant(m, b.constant_mean);
        cov = Eigen::MatrixXd::Constant(m, m, b.constant_variance);
      }
      for (Eigen::Index a = 0; a < m; ++a) {
        const Eigen::Index qa = rows[static_cast<std::size_t>(a)];
        out.mean[regime](qa) = mean(a);
        out.nugget[regime](qa) = nugget;
        for (Eigen::Index c = 0; c < m; ++c) out.covariance[regime](qa, rows[static_cast<std::size_t>(c)]) = cov(a, c);
      }
    }
  }
  return out;
}

SurrogatePrediction RegimeSurrogate::predict(const std::vector<double>& params, const std::vector<Query>& queries) const {
  const BranchPrediction b = predict_branches(params, queries);
  const Eigen::Index q = b.slipping.size();
  SurrogatePrediction out;
  out.slipping = b.slipping;
  out.mean.setZero(q);
  out.nugget.setZero(q);
  out.covariance.setZero(q, q);
  for (Eigen::Index a = 0; a < q; ++a) {
    const double pa = b.slipping(a);
    out.mean(a) = pa * b.mean[1](a) + (1 - pa) * b.mean[0](a);
    out.nugget(a) = pa * b.nugget[1](a) + (1 - pa) * b.nugget[0](a);
    for (Eigen::Index c = 0; c < q; ++c) {
      const double pc = b.slipping(c);
      out.covariance(a, c) = pa * pc * b.covariance[1](a, c) + (1 - pa) * (1 - pc) * b.covariance[0](a, c);
    }
    const double d = b.mean[1](a) - b.mean[0](a);
    out.covariance(a, a) += pa * (1 - pa) * (b.covariance[1](a, a) + b.covariance[0](a, a) + d * d);
  }
  return out;
}

std::vector<LooSummary> RegimeSurrogate::leave_one_out() const {
  if (models_.empty()) throw Error("RegimeSurrogate::leave_one_out called before fit");
  // Whole parameter sets are left out at once: a set's other speeds would vouch for it.
  std::map<std::vector<double>, int> set_of;
  std::vector<int> set(values_.size());
  for (std::size_t i = 0; i < values_.size(); ++i) set[i] = set_of.emplace(values_[i].params, static_cast<int>(set_of.size())).first->second;
  auto groups = [&](const std::vector<std::size_t>& members) {
    std::vector<int> g;
    for (std::size_t i : members) g.push_back(set[i]);
    return g;
  };
  // left-out slip probability of each classifier member, by value index
  std::vector<double> p_loo(values_.size(), constant_slip_);
  if (has_classifier_) {
    const std::vector<GpPrediction> c = classifier_.leave_group_out(groups(classifier_members_));
    for (std::size_t r = 0; r < classifier_members_.size(); ++r) {  // the trend as fitted to all runs
      const SimulatedValue& v = values_[classifier_members_[r]];
      p_loo[classifier_members_[r]] = normal_cdf((classifier_trend(input(v.params, v.condition)) + c[r].mean) / std::sqrt(c[r].variance + 1e-12));
    }
  }
  // the classifier's verdict for a value of another observable: that of the same run and condition
  for (std::size_t i = 0; i < values_.size(); ++i)
    if (values_[i].observable != 0)
      for (std::size_t c : classifier_members_)
        if (values_[c].run == values_[i].run && values_[c].condition == values_[i].condition) p_loo[i] = p_loo[c];

  std::vector<LooSummary> out(models_.size());
  for (std::size_t o = 0; o < models_.size(); ++o) {
    const Model& model = models_[o];
    LooSummary& s = out[o];
    double sum2 = 0, z2 = 0;
    int in68 = 0, in95 = 0;
    for (bool slipping : {false, true}) {
      const Branch& own = slipping ? model.slipping : model.rolling;
      const Branch& other = slipping ? model.rolling : model.slipping;
      std::vector<GpPrediction> loo;
      if (own.has_gp) loo = own.gp.leave_group_out(groups(own.members));
      for (std::size_t r = 0; r < own.members.size(); ++r) {
        const SimulatedValue& v = values_[own.members[r]];
        const Eigen::VectorXd x = input(v.params, v.condition);
        double m_own = 0, v_own = 0;
        if (own.has_gp) {
          m_own = loo[r].mean;
          v_own = loo[r].variance;  // includes this value's noise
        } else {
          double sum = 0;
          int count = 0;
          for (std::size_t j : own.members) if (set[j] != set[own.members[r]]) sum += values_[j].value, ++count;
          m_own = count > 0 ? sum / count : other.has_gp ? other.gp.predict_mean(x) : other.constant_mean;
          v_own = own.constant_variance;
        }
        double m_other = other.constant_mean, v_other = other.constant_variance;
        if (other.has_gp) {
          const GpPrediction pr = other.gp.predict(x);
          m_other = pr.mean;
          v_other = pr.variance + other.gp.hyperparameters().noise_variance;
        }
        const double p = p_loo[own.members[r]];
        const auto [mean, var] = slipping ? mixture(p, m_own, v_own, m_other, v_other) : mixture(p, m_other, v_other, m_own, v_own);
        const double e = mean - v.value;
        const double sd = std::sqrt(var + v.standard_error * v.standard_error * (own.has_gp ? 0.0 : 1.0));
        sum2 += e * e;
        z2 += e * e / (sd * sd);
        s.max_abs_error = std::max(s.max_abs_error, std::fabs(e));
        in68 += std::fabs(e) <= sd ? 1 : 0;
        in95 += std::fabs(e) <= 1.96 * sd ? 1 : 0;
        if ((p > 0.5) != slipping) ++s.regime_misclassified;
        ++s.points;
      }
    }
    if (s.points > 0) {
      const double n = s.points;
      s.rmse = std::sqrt(sum2 / n);
      s.mean_z2 = z2 / n;
      s.within_68 = in68 / n;
      s.within_95 = in95 / n;
    }
  }
  return out;
}

nlohmann::json RegimeSurrogate::describe(const std::vector<std::string>& names, const std::vector<std::string>& observable_names) const {
  using nlohmann::json;
  auto gp_json = [&](const Branch& b) -> json {
    if (!b.has_gp) return {{"kind", "constant"}, {"runs", b.members.size()}, {"mean", b.constant_mean}, {"sd", std::sqrt(b.constant_variance)}};
    const GpHyperparameters h = b.gp.hyperparameters();
    json lengths = json::object();
    for (int k = 0; k < dims_; ++k) lengths[names[static_cast<std::size_t>(k)]] = h.length_scales[static_cast<std::size_t>(k)];
    lengths["condition"] = h.length_scales[static_cast<std::size_t>(dims_)];
    return {{"kind", "gaussian_process"}, {"runs", b.members.size()}, {"length_scales", lengths},
            {"signal_sd", std::sqrt(h.signal_variance)}, {"nugget_sd", std::sqrt(h.noise_variance)}};
  };
  const std::vector<LooSummary> loo = leave_one_out();
  json obs = json::object();
  for (std::size_t o = 0; o < models_.size(); ++o) {
    const LooSummary& s = loo[o];
    obs[observable_names[o]] = {
        {"rolling", gp_json(models_[o].rolling)},
        {"slipping", gp_json(models_[o].slipping)},
        {"loo", {{"points", s.points}, {"rmse", s.rmse}, {"max_abs_error", s.max_abs_error}, {"mean_z2", s.mean_z2},
                 {"coverage_68", s.within_68}, {"coverage_95", s.within_95}, {"regime_misclassified", s.regime_misclassified}}}};
  }
  return {{"kind", "regime mixture: classifier of slipping runs + Gaussian process per regime (Matern 5/2 ARD over "
                   "parameters and condition)"},
          {"slipping_runs", slipping_runs_},
          {"classifier", has_classifier_ ? "gaussian process on labels +-1, probit" : constant_slip_ > 0 ? "every run slips" : "no run slips"},
          {"observables", obs}};
}

}  // namespace grancal::calibration
