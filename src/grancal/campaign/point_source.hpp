#pragma once
// Where a campaign's parameter sets come from: a fixed design (full factorial, Latin
// hypercube) known in advance, or a surrogate-guided search that proposes the next set
// once earlier ones have been evaluated (all their speeds finished).
#include <memory>
#include <optional>
#include <vector>

#include "grancal/calibration/surrogate.hpp"
#include "grancal/campaign/campaign_spec.hpp"

namespace grancal::campaign {

struct RunRecord;

struct ParameterSet {
  int point = 0;               // 1-based; a full factorial's numbering is the thesis's Table 4
  std::vector<double> values;  // in the campaign's parameter order
};

class PointSource {
 public:
  virtual ~PointSource() = default;
  // The next parameter set to run, or nullopt if none can be proposed now (a search
  // waiting for results) or ever (see exhausted()).
  virtual std::optional<ParameterSet> next() = 0;
  // All conditions of a set have finished (records hold one run per speed, in order).
  virtual void evaluated(const ParameterSet& set, const std::vector<RunRecord>& records) = 0;
  // No set will ever come again.
  virtual bool exhausted() const = 0;
  // Number of sets the campaign will run at most (for progress and ETA).
  virtual int planned() const = 0;
  // On --resume: a set found in the store (complete or not); sets are numbered past it.
  // Returns false for a set the source does not take (outside a sequential design's bounds):
  // it is then neither completed nor used.
  virtual bool restore(const ParameterSet& set, const std::vector<RunRecord>& records, bool complete) = 0;
  // On --resume, after the last restore(): every stored set has been handed over.
  virtual void restored() {}
  // Whether the source wants incomplete stored sets completed (a search does).
  virtual bool replays_incomplete() const = 0;
  // How many runs the executor runs at once (a sequential design sizes its batches by it).
  virtual void set_parallel(int runs_at_once) { (void)runs_at_once; }
};

// The design's parameter sets for full factorial and Latin hypercube designs.
std::vector<ParameterSet> fixed_design(const CampaignSpec& spec);

// The weighted objective of one parameter set: sum over conditions of
// w_c ((angle_c - measured_c) / u_c)^2 (u = 1 where no uncertainty is given).
// nullopt if any run failed.
std::optional<double> weighted_objective(const CampaignSpec& spec, const std::vector<RunRecord>& records);

// The simulated values of a set's successful runs for the posterior: the mean angle (observable
// 0), the upper (1) and lower (2) angles where finite, each with the angle's standard error.
std::vector<calibration::SimulatedValue> simulated_values(const std::vector<RunRecord>& records);

// With screening ([design] screen_deg), the sets whose screening run lay more than screen_deg
// past the measured angle there on the given side (above or below it) and that have no run
// at `rpm`: they were screened out and say nothing at that speed, so a measured angle at rpm
// beyond the runs there may lie within their reach. Empty without screening, or at the
// screening speed itself.
std::vector<int> screened_out_past(const CampaignSpec& spec, const std::vector<RunRecord>& records, double rpm, bool above);

// The source for a campaign's design kind.
std::unique_ptr<PointSource> make_point_source(const CampaignSpec& spec);

}  // namespace grancal::campaign
