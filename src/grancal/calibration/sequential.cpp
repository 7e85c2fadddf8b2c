#include "grancal/calibration/sequential.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "grancal/calibration/design.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"

namespace grancal::calibration {
namespace {

bool same_point(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return false;
  for (std::size_t k = 0; k < a.size(); ++k)
    if (std::fabs(a[k] - b[k]) > 1e-9 * std::max({1.0, std::fabs(a[k]), std::fabs(b[k])})) return false;
  return true;
}

double overlap(const std::vector<bool>& a, const std::vector<bool>& b) {
  if (a.size() != b.size()) return 0.0;
  std::size_t both = 0, either = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    both += a[i] && b[i] ? 1 : 0;
    either += a[i] || b[i] ? 1 : 0;
  }
  return either == 0 ? 1.0 : static_cast<double>(both) / static_cast<double>(either);
}

}  // namespace

SequentialDesign::SequentialDesign(SequentialProblem problem, SequentialOptions options)
    : problem_(std::move(problem)), options_(options) {
  if (problem_.bounds.empty()) throw ParameterError("sequential design", "needs at least one parameter");
  if (options_.initial_points < 2) throw ParameterError("sequential design initial_points", options_.initial_points, "at least 2");
  if (options_.budget < options_.initial_points)
    throw ParameterError("sequential design budget",
                         fmt::format("{} parameter sets is smaller than the start design's {}", options_.budget, options_.initial_points));
  if (options_.batch < 1) throw ParameterError("sequential design batch", options_.batch, "at least 1");
  if (problem_.measurements.empty()) throw ParameterError("sequential design", "needs at least one measurement");
  std::vector<Factor> factors;
  for (std::size_t k = 0; k < problem_.bounds.size(); ++k)
    factors.push_back({problem_.names.at(k), {}, problem_.bounds[k].first, problem_.bounds[k].second});
  for (const DesignPoint& p : latin_hypercube(factors, options_.initial_points, options_.seed)) start_.push_back(p.values);
}

void SequentialDesign::set_batch(int batch) { options_.batch = std::max(1, batch); }

std::vector<double> SequentialDesign::to_unit(const std::vector<double>& x) const {
  std::vector<double> u(x.size());
  for (std::size_t k = 0; k < x.size(); ++k)
    u[k] = (x[k] - problem_.bounds[k].first) / (problem_.bounds[k].second - problem_.bounds[k].first);
  return u;
}

void SequentialDesign::fit(const std::vector<SimulatedValue>& values, RegimeSurrogate& surrogate,
                           std::optional<Posterior>& posterior) const {
  posterior.reset();
  if (values.empty()) return;
  surrogate.fit(values, problem_.observables, options_.seed + 11);
  PosteriorOptions po;
  po.names = problem_.names;
  po.bounds = problem_.bounds;
  po.grid = options_.grid;
  po.samples = 0;
  posterior.emplace(surrogate, problem_.measurements, po);
}

void SequentialDesign::refit() {
  if (!stale_) return;
  stale_ = false;
  fit(values_, surrogate_, posterior_);
}

const Posterior* SequentialDesign::posterior() {
  refit();
  return posterior_ ? &*posterior_ : nullptr;
}

bool SequentialDesign::done() const {
  if (pending() > 0) return false;
  return proposed_ >= options_.budget || (converged_ && proposed_ >= converged_after_ + options_.batch - 1);
}

int SequentialDesign::pending() const {
  return static_cast<int>(std::count_if(sets_.begin(), sets_.end(), [](const Set& s) { return !s.finished; }));
}

std::string SequentialDesign::stop_reason() const {
  if (!done()) return "";
  if (converged_) {
    std::string reason = fmt::format(
        "the 95 % credible region stopped moving (overlap >= {} for {} sets in a row, surrogate share of the variance "
        "{:.2f} <= {}) after {} parameter sets",
        options_.stable_overlap, options_.stable_sets, converged_share_, options_.max_surrogate_share, converged_after_);
    const int more = reported_ - converged_after_;  // the batch's sets placed before then: run, and in the answer
    if (more == 1) reason += fmt::format("; 1 more set, placed before then (batch {}), was run and is used", options_.batch);
    if (more > 1) reason += fmt::format("; {} more sets, placed before then (batch {}), were run and are used", more, options_.batch);
    return reason;
  }
  return fmt::format("budget of {} parameter sets reached", options_.budget);
}

bool SequentialDesign::claimed(const std::vector<double>& x) const {
  return std::any_of(sets_.begin(), sets_.end(), [&](const Set& s) { return same_point(s.params, x); });
}

void SequentialDesign::resume_in_flight(const std::vector<double>& params) {
  if (params.size() != problem_.bounds.size())
    throw ParameterError("sequential design resume", fmt::format("{} parameters, expected {}", params.size(), problem_.bounds.size()));
  if (claimed(params)) return;  // already handed out or finished: one set, not two
  ++proposed_;
  sets_.push_back({params, false, {}});
}

std::optional<std::vector<double>> SequentialDesign::next() {
  if (proposed_ >= options_.budget) return std::nullopt;
  // Converged at set t: the batch - 1 sets after it are placed from sets before t, so they run
  // whether or not they were handed out before t finished (the same sets whatever the timing).
  if (converged_ && proposed_ >= converged_after_ + options_.batch - 1) return std::nullopt;
  if (proposed_ < options_.initial_points) {
    // The first start point not yet handed out or finished, matched by its parameters: a
    // resumed store may hold any of them (a set killed before its first run was stored leaves a gap).
    for (const std::vector<double>& x : start_) {
      if (claimed(x)) continue;
      ++proposed_;
      sets_.push_back({x, false, {}});
      return x;
    }
  }
  // set s = proposed_ + 1 is placed from exactly sets 1..from ("Batches without timing")
  const int from = std::max(options_.initial_points, proposed_ + 1 - options_.batch);
  if (reported_ < from) return std::nullopt;
  std::vector<double> x = place(from);
  ++proposed_;
  sets_.push_back({x, false, {}});
  return x;
}

std::pair<const RegimeSurrogate*, const Posterior*> SequentialDesign::fit_of_first(int sets) {
  if (sets >= reported_) {
    refit();
    return {&surrogate_, posterior_ ? &*posterior_ : nullptr};
  }
  if (subset_sets_ != sets) {  // the same values in the same order: the fit the design had then
    subset_sets_ = sets;
    const auto n = static_cast<std::ptrdiff_t>(values_after_[static_cast<std::size_t>(sets) - 1]);
    fit({values_.begin(), values_.begin() + n}, subset_surrogate_, subset_posterior_);
  }
  return {&subset_surrogate_, subset_posterior_ ? &*subset_posterior_ : nullptr};
}

std::vector<double> SequentialDesign::place(int from_sets) {
  const auto [surrogate, posterior] = fit_of_first(from_sets);
  if (!posterior) {  // nothing succeeded yet: a point of a larger Latin hypercube
    std::vector<Factor> factors;
    for (std::size_t k = 0; k < problem_.bounds.size(); ++k)
      factors.push_back({problem_.names[k], {}, problem_.bounds[k].first, problem_.bounds[k].second});
    return latin_hypercube(factors, options_.budget, options_.seed + 1)[static_cast<std::size_t>(proposed_ % options_.budget)].values;
  }
  const Posterior& post = *posterior;
  std::vector<Query> queries;
  for (const MeasuredValue& m : post.measurements()) queries.push_back({m.condition, m.observable});
  // kept away from the sets handed out after those it is placed from, finished or not
  std::vector<std::vector<double>> avoid;
  for (std::size_t t = static_cast<std::size_t>(from_sets); t < sets_.size(); ++t) avoid.push_back(to_unit(sets_[t].params));
  // A set already run is not proposed again: a drum set's runs are deterministic (the base
  // case's seed, the same fill), so a second set there repeats the first to the bit.
  const auto run_before = [&](const std::vector<double>& x) {
    for (std::size_t t = 0; t < static_cast<std::size_t>(from_sets); ++t)
      if (same_point(sets_[t].params, x)) return true;
    return false;
  };
  const double r2 = 2 * options_.spread_radius * options_.spread_radius;
  double best = -1;
  std::size_t best_node = 0;
  // the nodes holding the posterior: the 99.9 % region (the rest scores ~0 anyway)
  const std::vector<bool> candidates = post.region(0.999);
  for (std::size_t i = 0; i < post.nodes(); ++i) {
    if (!candidates[i]) continue;
    const std::vector<double> x = post.node(i);
    if (run_before(x)) continue;
    const SurrogatePrediction p = surrogate->predict(x, queries);
    double gain = 0;
    for (std::size_t q = 0; q < queries.size(); ++q) {
      const double s2 = p.covariance(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(q));
      const double u = post.measurements()[q].uncertainty;
      gain += s2 / (s2 + u * u);
    }
    double a = post.node_mass()[i] * gain;
    const std::vector<double> ux = to_unit(x);
    for (const auto& t : avoid) {
      double d2 = 0;
      for (std::size_t k = 0; k < ux.size(); ++k) d2 += (ux[k] - t[k]) * (ux[k] - t[k]);
      a *= 1 - std::exp(-d2 / r2);
    }
    if (a > best) best = a, best_node = i;
  }
  return post.node(best_node);
}

double SequentialDesign::surrogate_share(const std::vector<bool>& region) const {
  const Posterior& post = *posterior_;
  std::vector<Query> queries;
  for (const MeasuredValue& m : post.measurements()) queries.push_back({m.condition, m.observable});
  double sum = 0, mass = 0;
  for (std::size_t i = 0; i < region.size(); ++i) {
    if (!region[i]) continue;
    const SurrogatePrediction p = surrogate_.predict(post.node(i), queries);
    double share = 0;
    for (std::size_t q = 0; q < queries.size(); ++q) {
      const double s2 = p.covariance(static_cast<Eigen::Index>(q), static_cast<Eigen::Index>(q));
      const double u = post.measurements()[q].uncertainty;
      share += s2 / (s2 + u * u);
    }
    sum += post.node_mass()[i] * share / static_cast<double>(queries.size());
    mass += post.node_mass()[i];
  }
  return mass > 0 ? sum / mass : 1.0;
}

void SequentialDesign::report(const std::vector<double>& params, const std::vector<SimulatedValue>& values) {
  if (params.size() != problem_.bounds.size())
    throw ParameterError("sequential design report", fmt::format("{} parameters, expected {}", params.size(), problem_.bounds.size()));
  // the first unfinished set with these parameters; none: a set from a resumed store
  auto it = std::find_if(sets_.begin(), sets_.end(), [&](const Set& s) { return !s.finished && same_point(s.params, params); });
  if (it == sets_.end()) {
    ++proposed_;
    sets_.push_back({params, false, {}});
    it = sets_.end() - 1;
  }
  it->finished = true;
  it->values = values;
  while (reported_ < static_cast<int>(sets_.size()) && sets_[static_cast<std::size_t>(reported_)].finished)
    enter(sets_[static_cast<std::size_t>(reported_)]);
}

void SequentialDesign::enter(Set& set) {
  ++reported_;
  std::size_t used = 0;
  for (const SimulatedValue& v : set.values)  // observables no measurement asks for are not modelled here
    if (v.observable < problem_.observables) values_.push_back(v), ++used;
  set.values.clear();
  set.values.shrink_to_fit();
  values_after_.push_back(values_.size());
  stale_ = true;
  if (reported_ <= options_.initial_points || used == 0) return;
  ++sequential_reported_;
  refit();
  if (!posterior_) return;
  const std::vector<bool> region = posterior_->region(0.95);
  const double kept = overlap(region, last_region_), share = surrogate_share(region);
  stable_ = kept >= options_.stable_overlap && share <= options_.max_surrogate_share ? stable_ + 1 : 0;
  entries_.push_back({reported_, kept, share, stable_});
  last_region_ = region;
  // A set of the batch placed before convergence that moves the region again (or leaves it to
  // the surrogate): the region had not stopped moving, and the design goes on.
  if (converged_ && stable_ == 0) {
    converged_ = false;
    ++reopened_;
  }
  if (!converged_ && stable_ >= options_.stable_sets && sequential_reported_ >= options_.min_sequential) {
    converged_ = true;
    converged_share_ = share;
    converged_after_ = reported_;
  }
}

}  // namespace grancal::calibration
