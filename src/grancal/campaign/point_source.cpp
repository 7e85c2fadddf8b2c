#include "grancal/campaign/point_source.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include "grancal/calibration/design.hpp"
#include "grancal/campaign/store.hpp"
#include "grancal/core/error.hpp"

namespace grancal::campaign {

std::unique_ptr<PointSource> make_surrogate_source(const CampaignSpec& spec);   // surrogate_source.cpp
std::unique_ptr<PointSource> make_sequential_source(const CampaignSpec& spec);  // sequential_source.cpp

namespace {

std::vector<calibration::Factor> factors(const CampaignSpec& spec) {
  std::vector<calibration::Factor> out;
  for (const Parameter& p : spec.parameters) out.push_back({p.key, p.levels, p.lo, p.hi});
  return out;
}

class FixedSource final : public PointSource {
 public:
  explicit FixedSource(std::vector<ParameterSet> sets) : sets_(std::move(sets)) {}
  std::optional<ParameterSet> next() override {
    if (next_ >= sets_.size()) return std::nullopt;
    return sets_[next_++];
  }
  void evaluated(const ParameterSet&, const std::vector<RunRecord>&) override {}
  bool exhausted() const override { return next_ >= sets_.size(); }
  int planned() const override { return static_cast<int>(sets_.size()); }
  bool restore(const ParameterSet&, const std::vector<RunRecord>&, bool) override { return true; }
  bool replays_incomplete() const override { return false; }

 private:
  std::vector<ParameterSet> sets_;
  std::size_t next_ = 0;
};

}  // namespace

std::vector<ParameterSet> fixed_design(const CampaignSpec& spec) {
  std::vector<calibration::DesignPoint> points;
  if (spec.design.kind == DesignKind::full_factorial) points = calibration::full_factorial(factors(spec));
  else if (spec.design.kind == DesignKind::latin_hypercube)
    points = calibration::latin_hypercube(factors(spec), spec.design.points, spec.design.seed);
  else throw Error("fixed_design: a surrogate design has no fixed parameter sets");
  std::vector<ParameterSet> sets;
  for (const calibration::DesignPoint& p : points) sets.push_back({p.run, p.values});
  return sets;
}

std::optional<double> weighted_objective(const CampaignSpec& spec, const std::vector<RunRecord>& records) {
  double sum = 0.0;
  for (const RunRecord& r : records) {
    if (r.status != "ok") return std::nullopt;
    for (const Condition& c : spec.conditions) {
      if (c.rpm != r.rpm) continue;
      const double z = (r.angle.mean - c.angle_deg) / c.uncertainty_deg.value_or(1.0);
      sum += c.weight * z * z;
    }
  }
  return sum;
}

std::vector<calibration::SimulatedValue> simulated_values(const std::vector<RunRecord>& records) {
  std::vector<calibration::SimulatedValue> out;
  for (const RunRecord& r : records) {
    if (r.status != "ok" || !std::isfinite(r.angle.mean)) continue;
    const double se = std::isfinite(r.angle.stderr_) ? r.angle.stderr_ : 0.0;
    const bool slipping = r.regime == "slipping";
    out.push_back({r.params, r.rpm, observable_angle, r.angle.mean, se, slipping, r.run});
    if (std::isfinite(r.angle.upper)) out.push_back({r.params, r.rpm, observable_upper_angle, r.angle.upper, se, slipping, r.run});
    if (std::isfinite(r.angle.lower)) out.push_back({r.params, r.rpm, observable_lower_angle, r.angle.lower, se, slipping, r.run});
    // one value per run, without a standard error of its own: the surrogate's nugget learns their scatter
    if (std::isfinite(r.curvature)) out.push_back({r.params, r.rpm, observable_curvature, r.curvature, 0.0, slipping, r.run});
    if (std::isfinite(r.first_avalanche_deg))
      out.push_back({r.params, r.rpm, observable_first_avalanche, r.first_avalanche_deg, 0.0, slipping, r.run});
  }
  return out;
}

std::vector<int> screened_out_past(const CampaignSpec& spec, const std::vector<RunRecord>& records, double rpm, bool above) {
  if (!(spec.design.screen_deg > 0.0) || !spec.design.screen_rpm || rpm == *spec.design.screen_rpm) return {};
  const auto screen = std::find_if(spec.conditions.begin(), spec.conditions.end(),
                                   [&](const Condition& c) { return c.rpm == *spec.design.screen_rpm; });
  if (screen == spec.conditions.end()) return {};
  std::set<int> past, here;
  for (const RunRecord& r : records) {
    if (r.status != "ok") continue;
    if (r.rpm == rpm) here.insert(r.point);
    const double beyond = above ? r.angle.mean - screen->angle_deg : screen->angle_deg - r.angle.mean;
    if (r.rpm == screen->rpm && beyond > spec.design.screen_deg) past.insert(r.point);
  }
  std::vector<int> out;
  for (int p : past)
    if (!here.count(p)) out.push_back(p);
  return out;
}

std::unique_ptr<PointSource> make_point_source(const CampaignSpec& spec) {
  if (spec.design.kind == DesignKind::surrogate) return make_surrogate_source(spec);
  if (spec.design.kind == DesignKind::sequential) return make_sequential_source(spec);
  return std::make_unique<FixedSource>(fixed_design(spec));
}

}  // namespace grancal::campaign
