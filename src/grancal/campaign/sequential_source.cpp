// Sequential design (`[design] kind = "sequential"`): drives grancal::calibration::
// SequentialDesign. A set is proposed when a worker is free and fewer than a batch of sets are
// in flight; it is reported once all its speeds have finished, with every observable of its
// successful runs. On --resume, a stored set whose speeds have not all finished is in flight
// again (the driver runs the rest), so the design neither proposes it twice nor forgets it.
// Stored sets outside the campaign's bounds (bounds narrowed between sessions) are left out,
// with a warning.
#include <algorithm>
#include <cmath>
#include <string>
#include <fmt/ranges.h>

#include "grancal/calibration/sequential.hpp"
#include "grancal/campaign/point_source.hpp"
#include "grancal/campaign/store.hpp"
#include "grancal/core/log.hpp"

namespace grancal::campaign {

calibration::SequentialProblem sequential_problem(const CampaignSpec& spec);  // below, also used by the answer

namespace {

class SequentialSource final : public PointSource {
 public:
  explicit SequentialSource(const CampaignSpec& spec) : spec_(spec), design_(sequential_problem(spec), options(spec)) {}

  std::optional<ParameterSet> next() override {
    std::optional<std::vector<double>> x = design_.next();
    if (!x) return std::nullopt;
    return ParameterSet{next_point_++, *x};
  }
  void evaluated(const ParameterSet& set, const std::vector<RunRecord>& records) override { report(set, records); }
  bool exhausted() const override { return design_.done(); }
  int planned() const override { return spec_.design.budget; }
  bool restore(const ParameterSet& set, const std::vector<RunRecord>& records, bool complete) override {
    next_point_ = std::max(next_point_, set.point + 1);
    if (!inside(set.values)) {
      log::warn("sequential design: stored set {} lies outside the campaign's bounds and is not used", set.point);
      return false;
    }
    restoring_ = true;
    if (complete) report(set, records);
    else design_.resume_in_flight(set.values);  // the driver finishes it; report() then
    restoring_ = false;
    return true;
  }
  // A resumed store past its start design is checked once, against all its finished sets, not
  // against the start design's alone as when the start design finished. A stop is said here,
  // once every stored set is back: while they come back, a set run after the one that
  // converged may not have been handed over yet.
  void restored() override {
    if (unreached_pending_) {
      unreached_pending_ = false;
      warn_unreached();
    }
    if (design_.done()) log::info("sequential design: {}", design_.stop_reason());
  }
  bool replays_incomplete() const override { return true; }
  void set_parallel(int runs_at_once) override {
    const int speeds = static_cast<int>(spec_.conditions.size());
    // default: the sets that fill the workers, plus one where their runs cannot keep every
    // worker busy (5 speeds on 2 workers: the fifth run would run alone); docs/CALIBRATION.md,
    // "Sets in flight"
    const int workers = std::max(1, runs_at_once);
    const int fill = std::max(1, (workers + speeds - 1) / speeds);
    const bool uneven = (fill * speeds) % workers != 0;
    const int batch = spec_.design.batch > 0 ? spec_.design.batch : fill + (uneven ? 1 : 0);
    design_.set_batch(batch);
    log::info("sequential design: {} parameter sets in flight at once ({} runs at once, {} speeds per set)", batch,
              runs_at_once, speeds);
  }

 private:
  static calibration::SequentialOptions options(const CampaignSpec& spec) {
    calibration::SequentialOptions o;
    o.initial_points = spec.design.initial_points;
    o.budget = spec.design.budget;
    o.batch = std::max(1, spec.design.batch);
    o.stable_overlap = spec.design.stable_overlap;
    o.stable_sets = spec.design.stable_sets;
    o.seed = spec.design.seed;
    o.grid = spec.answer.region_grid;
    return o;
  }
  bool inside(const std::vector<double>& x) const {
    for (std::size_t k = 0; k < x.size(); ++k)
      if (x[k] < spec_.parameters[k].lo || x[k] > spec_.parameters[k].hi) return false;
    return true;
  }
  void report(const ParameterSet& set, const std::vector<RunRecord>& records) {
    const std::vector<calibration::SimulatedValue> values = simulated_values(records);
    if (values.empty()) log::warn("sequential design: set {} has no successful run", set.point);
    for (const RunRecord& r : records) all_.push_back(r);
    const int before = design_.reported();
    const std::size_t entered = design_.entries().size();
    const int reopened = design_.reopened();
    design_.report(set.values, values);
    const int after = design_.reported();
    const int start = spec_.design.initial_points;
    if (before < start && after >= start) {
      if (restoring_) unreached_pending_ = true;
      else warn_unreached();
    }
    if (after == before)
      log::info("sequential design: set {} done; it enters the posterior once the sets handed out before it have finished",
                set.point);
    // one line per set entering the posterior: a set that waited for this one enters with it
    const calibration::SequentialOptions rule = options(spec_);
    for (std::size_t k = entered; k < design_.entries().size(); ++k) {
      const calibration::SequentialDesign::Entry& e = design_.entries()[k];
      const std::string why = e.stable_in_a_row > 0           ? std::string()
                              : e.overlap < rule.stable_overlap ? fmt::format(" (overlap below {:g})", rule.stable_overlap)
                                                                : fmt::format(" (share above {:g})", rule.max_surrogate_share);
      // past the rule's count (a set handed out before convergence, entering after it) the count goes on
      const std::string count =
          e.stable_in_a_row > rule.stable_sets
              ? fmt::format("{} sets in a row have kept the region, where the rule asks for {}", e.stable_in_a_row,
                            rule.stable_sets)
              : fmt::format("{} of the {} sets in a row that must keep the region{}", e.stable_in_a_row,
                            rule.stable_sets, why);
      log::info("sequential design: set {} done ({} of at most {} in the posterior{}); 95 % region overlap with the "
                "previous {:.2f}, surrogate share of its variance {:.2f}; {}",
                e.set, e.set, spec_.design.budget,
                e.set == set.point ? std::string() : fmt::format(", entering with set {}, which it waited for", set.point),
                e.overlap, e.surrogate_share, count);
    }
    if (design_.reopened() > reopened)
      log::info("sequential design: set {}, placed before the region had stopped moving, moved it again (overlap {:.2f}, "
                "surrogate share {:.2f}): the design goes on", set.point, design_.last_overlap(), design_.last_surrogate_share());
    if (design_.done() && !restoring_) log::info("sequential design: {}", design_.stop_reason());
  }
  // A measured angle beyond every angle the start design (on --resume: the stored sets) reached
  // at that speed; where sets screened out past it at the screening speed did not run this speed
  // (screened_out_past), they may well reach it, and that is said instead of a warning.
  void warn_unreached() const {
    const int sets = design_.reported();
    const std::string reached =
        sets > spec_.design.initial_points ? fmt::format("the {} sets finished so far reached", sets) : "the start design reached";
    for (const Condition& c : spec_.conditions) {
      double lo = INFINITY, hi = -INFINITY;
      for (const RunRecord& r : all_)
        if (r.status == "ok" && r.rpm == c.rpm) lo = std::min(lo, r.angle.mean), hi = std::max(hi, r.angle.mean);
      if (!(lo <= hi) || (c.angle_deg >= lo && c.angle_deg <= hi)) continue;
      const bool above = c.angle_deg > hi;
      const std::vector<int> missed = screened_out_past(spec_, all_, c.rpm, above);
      if (!missed.empty())
        log::info("condition {} rpm: the measured angle {} deg lies outside the {:.1f}-{:.1f} deg {} at this speed; but "
                  "set(s) {}, screened out at {} rpm {} the measured angle there, did not run this speed",
                  c.rpm, c.angle_deg, lo, hi, reached, fmt::join(missed, ", "), *spec_.design.screen_rpm,
                  above ? "above" : "below");
      else
        log::warn("condition {} rpm: the measured angle {} deg lies outside the {:.1f}-{:.1f} deg {}; the design looks at "
                  "the edges of the box, and if no run reaches it the posterior piles up there",
                  c.rpm, c.angle_deg, lo, hi, reached);
    }
  }

  const CampaignSpec& spec_;
  calibration::SequentialDesign design_;
  std::vector<RunRecord> all_;
  int next_point_ = 1;
  bool restoring_ = false;          // inside restore()
  bool unreached_pending_ = false;  // the start design finished inside restore(): restored() checks
};

}  // namespace

calibration::SequentialProblem sequential_problem(const CampaignSpec& spec) {
  calibration::SequentialProblem p;
  p.names = spec.parameter_names();
  p.bounds = spec.bounds();
  p.observables = 1;
  for (const Condition& c : spec.conditions) {
    const double w = c.weight;
    p.measurements.push_back({c.rpm, 0, c.angle_deg, c.uncertainty_deg.value_or(1.0), w});
    for (const ExtraObservable& e : c.extra) {
      p.measurements.push_back({c.rpm, e.observable, e.value_deg, e.uncertainty_deg, w});
      p.observables = std::max(p.observables, e.observable + 1);
    }
  }
  return p;
}

std::unique_ptr<PointSource> make_sequential_source(const CampaignSpec& spec) { return std::make_unique<SequentialSource>(spec); }

}  // namespace grancal::campaign
