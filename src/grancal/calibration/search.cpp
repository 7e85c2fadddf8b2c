#include "grancal/calibration/search.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <nlopt.hpp>

#include "grancal/calibration/design.hpp"
#include "grancal/calibration/gaussian_process.hpp"
#include "grancal/calibration/statistics.hpp"
#include "grancal/core/error.hpp"

namespace grancal::calibration {
namespace {

constexpr double same_point_tolerance = 1e-9;  // unit-cube distance below which two points are one
constexpr int local_polish_starts = 3;
constexpr double local_spread = 0.05;          // std. dev. of the candidates around the incumbent
constexpr double known_tolerance = 1e-3;       // unit-cube distance to an evaluated or pending point: no news
constexpr int exploit_fraction = 5;            // the last budget / 5 points minimise the posterior mean

// Expected improvement below f_best for a Gaussian N(mean, var) (Jones et al. 1998, eq. 15):
// EI = (f_best - mu) Phi(z) + s phi(z), z = (f_best - mu) / s.
double expected_improvement(const GpPrediction& p, double f_best) {
  const double s = std::sqrt(p.variance);
  const double gain = f_best - p.mean;
  if (s < 1e-12) return std::max(gain, 0.0);
  const double z = gain / s;
  return gain * normal_cdf(z) + s * normal_pdf(z);
}

double distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) { return (a - b).norm(); }

// Minimum of the GP posterior mean over the unit cube: the best screened candidate, polished
// by a bounded local search.
Eigen::VectorXd minimise_mean(const GaussianProcess& gp, const std::vector<std::pair<double, Eigen::VectorXd>>& candidates,
                              Eigen::Index d) {
  Eigen::VectorXd best = candidates.front().second;
  double best_mean = gp.predict_mean(best);
  for (const auto& c : candidates) {
    const double m = gp.predict_mean(c.second);
    if (m < best_mean) best_mean = m, best = c.second;
  }
  auto objective = [](unsigned dim, const double* x, double*, void* data) {
    return static_cast<const GaussianProcess*>(data)->predict_mean(Eigen::Map<const Eigen::VectorXd>(x, dim));
  };
  nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(d));
  opt.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(d), 0.0));
  opt.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(d), 1.0));
  opt.set_min_objective(objective, const_cast<GaussianProcess*>(&gp));
  opt.set_maxeval(300);
  opt.set_xtol_abs(1e-7);
  std::vector<double> x(best.data(), best.data() + d);
  double value = best_mean;
  try {
    opt.optimize(x, value);
  } catch (const std::exception&) {
    return best;
  }
  return value < best_mean ? Eigen::VectorXd(Eigen::Map<const Eigen::VectorXd>(x.data(), d)) : best;
}

}  // namespace

SurrogateSearch::SurrogateSearch(std::vector<std::pair<double, double>> bounds, SearchOptions options)
    : bounds_(std::move(bounds)), options_(options), rng_(options.seed) {
  if (bounds_.empty()) throw ParameterError("search bounds", "need at least one parameter");
  for (const auto& [lo, hi] : bounds_)
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(lo < hi))
      throw ParameterError("search bounds", fmt::format("need finite lo < hi, got [{}, {}]", lo, hi));
  if (options_.budget < 1) throw ParameterError("search budget", options_.budget, "at least 1");
  if (options_.initial_points < 1) throw ParameterError("search initial_points", options_.initial_points, "at least 1");
  if (options_.patience < 1) throw ParameterError("search patience", options_.patience, "at least 1");
  if (options_.candidates < 1) throw ParameterError("search candidates", options_.candidates, "at least 1");
  require_non_negative("search min_improvement", options_.min_improvement);

  std::vector<Factor> unit(bounds_.size());
  for (Factor& f : unit) f.hi = 1.0;
  for (const DesignPoint& p : latin_hypercube(unit, std::min(options_.initial_points, options_.budget), options_.seed))
    initial_.push_back(Eigen::Map<const Eigen::VectorXd>(p.values.data(), static_cast<Eigen::Index>(p.values.size())));
}

Eigen::VectorXd SurrogateSearch::to_unit(const std::vector<double>& x) const {
  Eigen::VectorXd u(static_cast<Eigen::Index>(x.size()));
  for (std::size_t k = 0; k < x.size(); ++k)
    u(static_cast<Eigen::Index>(k)) = (x[k] - bounds_[k].first) / (bounds_[k].second - bounds_[k].first);
  return u;
}

std::vector<double> SurrogateSearch::from_unit(const Eigen::VectorXd& u) const {
  std::vector<double> x(bounds_.size());
  for (std::size_t k = 0; k < x.size(); ++k)
    x[k] = bounds_[k].first + u(static_cast<Eigen::Index>(k)) * (bounds_[k].second - bounds_[k].first);
  return x;
}

Eigen::VectorXd SurrogateSearch::random_unit_point() {
  Eigen::VectorXd u(static_cast<Eigen::Index>(bounds_.size()));
  for (Eigen::Index k = 0; k < u.size(); ++k) u(k) = rng_.uniform();
  return u;
}

std::vector<double> SurrogateSearch::next() {
  if (done()) throw Error("surrogate search is done: no further points");
  if (evaluations() + pending() >= options_.budget)
    throw Error(fmt::format("surrogate search budget of {} evaluations is fully handed out", options_.budget));
  Eigen::VectorXd u;
  last_expected_improvement_ = std::numeric_limits<double>::infinity();
  if (initial_issued_ < initial_.size()) {
    u = initial_[initial_issued_++];
  } else if (points_.empty()) {
    u = random_unit_point();  // nothing reported yet to build a surrogate on
  } else {
    u = propose();
  }
  pending_.push_back(u);
  return from_unit(u);
}

Eigen::VectorXd SurrogateSearch::propose() {
  const auto d = static_cast<Eigen::Index>(bounds_.size());
  const auto n = static_cast<Eigen::Index>(points_.size());
  Eigen::MatrixXd X(n, d);
  for (Eigen::Index i = 0; i < n; ++i) X.row(i) = points_[static_cast<std::size_t>(i)].transpose();
  // The objective itself is modelled: a log transform was tried and made the GP of a
  // sum-of-squares bowl too sharp at the incumbent (slower, less reliable convergence).
  const Eigen::VectorXd y = Eigen::Map<const Eigen::VectorXd>(values_.data(), n);
  GpOptions gp_options;
  gp_options.seed = options_.seed + static_cast<std::uint64_t>(n);
  GaussianProcess gp(gp_options);
  gp.fit(X, y, Eigen::VectorXd::Zero(n));
  const double f_best = y.minCoeff();

  if (!pending_.empty()) {  // kriging believer: pending points at the GP's own mean
    const auto m = static_cast<Eigen::Index>(pending_.size());
    Eigen::MatrixXd Xa(n + m, d);
    Eigen::VectorXd ya(n + m);
    Xa.topRows(n) = X;
    ya.head(n) = y;
    for (Eigen::Index j = 0; j < m; ++j) {
      Xa.row(n + j) = pending_[static_cast<std::size_t>(j)].transpose();
      ya(n + j) = gp.predict_mean(pending_[static_cast<std::size_t>(j)]);
    }
    const GpHyperparameters h = gp.hyperparameters();
    gp.fit(Xa, ya, Eigen::VectorXd::Zero(n + m), h);
  }

  // Screen candidates: uniform over the cube plus a cloud around the incumbent.
  std::vector<std::pair<double, Eigen::VectorXd>> scored;
  scored.reserve(static_cast<std::size_t>(options_.candidates));
  const Eigen::VectorXd& incumbent = points_[best_];
  for (int c = 0; c < options_.candidates; ++c) {
    Eigen::VectorXd u = random_unit_point();
    if (c % 4 == 0)
      for (Eigen::Index k = 0; k < d; ++k) u(k) = std::clamp(incumbent(k) + local_spread * rng_.normal(), 0.0, 1.0);
    scored.emplace_back(expected_improvement(gp.predict(u), f_best), std::move(u));
  }
  std::partial_sort(scored.begin(), scored.begin() + std::min<std::ptrdiff_t>(local_polish_starts, std::ssize(scored)),
                    scored.end(), [](const auto& a, const auto& b) { return a.first > b.first; });

  // Polish the best few with a bounded local search on the expected improvement.
  struct Context {
    const GaussianProcess* gp;
    double f_best;
  } context{&gp, f_best};
  auto objective = [](unsigned dim, const double* x, double*, void* data) {
    const auto* ctx = static_cast<const Context*>(data);
    return expected_improvement(ctx->gp->predict(Eigen::Map<const Eigen::VectorXd>(x, dim)), ctx->f_best);
  };
  nlopt::opt opt(nlopt::LN_BOBYQA, static_cast<unsigned>(d));
  opt.set_lower_bounds(std::vector<double>(static_cast<std::size_t>(d), 0.0));
  opt.set_upper_bounds(std::vector<double>(static_cast<std::size_t>(d), 1.0));
  opt.set_max_objective(objective, &context);
  opt.set_maxeval(200);
  opt.set_xtol_abs(1e-6);
  double best_ei = -1;
  Eigen::VectorXd best_u = scored.front().second;
  for (std::size_t s = 0; s < std::min<std::size_t>(local_polish_starts, scored.size()); ++s) {
    std::vector<double> x(scored[s].second.data(), scored[s].second.data() + d);
    double value = scored[s].first;
    try {
      opt.optimize(x, value);
    } catch (const std::exception&) {
      x.assign(scored[s].second.data(), scored[s].second.data() + d);  // keep the screened point
      value = scored[s].first;
    }
    if (value > best_ei) {
      best_ei = value;
      best_u = Eigen::Map<const Eigen::VectorXd>(x.data(), d);
    }
  }
  // A flat response so far shows no variation to exploit: no expected improvement.
  last_expected_improvement_ = y.maxCoeff() > y.minCoeff() ? std::max(best_ei, 0.0) : 0.0;
  auto known = [&](const Eigen::VectorXd& u, double tolerance) {
    for (const auto& p : points_)
      if (distance(p, u) < tolerance) return true;
    for (const auto& p : pending_)
      if (distance(p, u) < tolerance) return true;
    return false;
  };
  // The last part of the budget exploits: the minimum of the posterior mean, unless that
  // point is already known (then expected improvement as before).
  const int left = options_.budget - evaluations() - pending();
  if (left <= std::max(1, options_.budget / exploit_fraction)) {
    const Eigen::VectorXd u = minimise_mean(gp, scored, d);
    if (!known(u, known_tolerance)) return u;
  }
  // A point already known carries no information: then explore where the GP is least sure.
  if (best_ei <= 0 || known(best_u, known_tolerance)) {
    double best_var = -1;
    for (int c = 0; c < options_.candidates; ++c) {
      Eigen::VectorXd u = random_unit_point();
      const double v = gp.predict(u).variance;
      if (v > best_var) {
        best_var = v;
        best_u = u;
      }
    }
  }
  return best_u;
}

void SurrogateSearch::report(const std::vector<double>& x, double objective) {
  if (x.size() != bounds_.size())
    throw ParameterError("search point", fmt::format("has {} values, expected {}", x.size(), bounds_.size()));
  if (!std::isfinite(objective)) throw ParameterError("search objective", objective, "a finite value");
  const Eigen::VectorXd u = to_unit(x);
  if (!u.allFinite() || u.minCoeff() < -same_point_tolerance || u.maxCoeff() > 1 + same_point_tolerance)
    throw ParameterError("search point", "lies outside the search bounds");
  const auto match = std::find_if(pending_.begin(), pending_.end(),
                                  [&](const Eigen::VectorXd& p) { return distance(p, u) < same_point_tolerance * 1e3; });
  if (match != pending_.end()) pending_.erase(match);

  const bool first = values_.empty();
  const double previous_best = first ? std::numeric_limits<double>::infinity() : values_[best_];
  points_.push_back(u.cwiseMax(0.0).cwiseMin(1.0));
  values_.push_back(objective);
  if (objective < previous_best) best_ = values_.size() - 1;
  const bool improved = first || previous_best - objective > options_.min_improvement;
  if (evaluations() > options_.initial_points) since_improvement_ = improved ? 0 : since_improvement_ + 1;
}

bool SurrogateSearch::done() const {
  return evaluations() >= options_.budget ||
         (since_improvement_ >= options_.patience && last_expected_improvement_ < options_.min_improvement);
}

std::vector<double> SurrogateSearch::best_x() const {
  if (values_.empty()) return {};
  return from_unit(points_[best_]);
}

double SurrogateSearch::best_objective() const {
  return values_.empty() ? std::numeric_limits<double>::infinity() : values_[best_];
}

}  // namespace grancal::calibration
