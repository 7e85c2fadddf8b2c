// Surrogate-guided design: drives grancal::calibration::SurrogateSearch (ask/tell). A
// parameter set is proposed when a worker is free; it is reported to the search once all
// its speeds have finished, with the weighted objective of point_source.hpp.
#include <algorithm>

#include "grancal/calibration/search.hpp"
#include "grancal/campaign/point_source.hpp"
#include "grancal/campaign/store.hpp"
#include "grancal/core/log.hpp"

namespace grancal::campaign {
namespace {

class SurrogateSource final : public PointSource {
 public:
  explicit SurrogateSource(const CampaignSpec& spec) : spec_(spec), search_(spec.bounds(), options(spec)) {}

  std::optional<ParameterSet> next() override {
    if (exhausted()) return std::nullopt;
    // The first sets are independent; later ones wait until the search has a model, so
    // that it does not propose blindly more than the initial design.
    if (proposed_ >= spec_.design.initial_points && settled_ < spec_.design.initial_points) return std::nullopt;
    ++proposed_;
    return ParameterSet{next_point_++, search_.next()};
  }
  void evaluated(const ParameterSet& set, const std::vector<RunRecord>& records) override { report(set, records); }
  bool exhausted() const override { return search_.done() || proposed_ >= spec_.design.budget; }
  int planned() const override { return spec_.design.budget; }
  bool restore(const ParameterSet& set, const std::vector<RunRecord>& records, bool complete) override {
    ++proposed_;
    next_point_ = std::max(next_point_, set.point + 1);
    if (complete) report(set, records);
    return true;
  }
  bool replays_incomplete() const override { return true; }

 private:
  static calibration::SearchOptions options(const CampaignSpec& spec) {
    calibration::SearchOptions o;
    o.initial_points = spec.design.initial_points;
    o.budget = spec.design.budget;
    o.min_improvement = spec.design.min_improvement;
    o.patience = spec.design.patience;
    o.seed = spec.design.seed;
    return o;
  }
  void report(const ParameterSet& set, const std::vector<RunRecord>& records) {
    ++settled_;
    const std::optional<double> objective = weighted_objective(spec_, records);
    if (!objective) {
      log::warn("surrogate search: set {} has a failed run and is not reported to the search", set.point);
      return;
    }
    search_.report(set.values, *objective);
    log::info("surrogate search: set {} objective {:.4g} (best {:.4g} after {} evaluations)", set.point, *objective,
              search_.best_objective(), search_.evaluations());
  }

  const CampaignSpec& spec_;
  calibration::SurrogateSearch search_;
  int proposed_ = 0;
  int settled_ = 0;  // sets whose speeds have all finished (reported or failed)
  int next_point_ = 1;
};

}  // namespace

std::unique_ptr<PointSource> make_surrogate_source(const CampaignSpec& spec) { return std::make_unique<SurrogateSource>(spec); }

}  // namespace grancal::campaign
