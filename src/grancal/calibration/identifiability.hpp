#pragma once
// What the measurements pin and what they do not, read from the posterior's shape, in words a
// process engineer reads ("rolling friction 0.92-1.0 (95 %); sliding friction only bounded
// below, >= 0.48"), and which further measurement would pin the rest.
//
// Per parameter, from its marginal's 95 % highest-density interval [a, b] in the box [lo, hi]
// (one grid cell counts as touching a bound):
// first match of
//   unconstrained  (b - a) >= 0.9 (hi - lo)
//   pinned         (b - a) <= 0.15 (hi - lo)
//   bounded_below  the interval reaches hi but not lo: ">= a"
//   bounded_above  the interval reaches lo but not hi: "<= b"
//   pinned         (b - a) <= 0.35 (hi - lo)
//   interval       otherwise: "a-b (95 %), loosely pinned"
// A pair with |correlation| >= 0.6 whose joint 95 % region covers less than 0.7 x the product
// of their marginal intervals' shares is a trade-off: the data pin a combination of the two.
// Further measurements: every (observable, condition) the runs simulated but the campaign did
// not measure is scored, for each parameter not pinned, by |corr(prediction, parameter)| x
// sd(prediction) / sqrt(u^2 + surrogate variance) over posterior draws (u: the median
// uncertainty of the measurements of that observable, else of all). Score >= 1: recommended.
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "grancal/calibration/posterior.hpp"

namespace grancal::calibration {

struct IdentifiabilityInput {
  std::vector<std::string> labels;            // readable parameter names ("sliding friction")
  std::vector<std::string> observable_names;  // "angle", "upper_angle", ...
  // What the runs give that was not measured. An observable of which no condition measured a
  // value is scored against the median uncertainty of all measurements, so it must share
  // their unit.
  std::vector<Query> candidates;
  std::string condition_unit = "rpm";
  int draws = 300;
  std::vector<std::string> observable_units;  // by observable, for the text ("" for none); empty: "deg" for all
};

// JSON: {parameters: [{name, label, kind, interval_95, interval_68, map, text}], trade_offs:
// [{parameters, correlation, text}], further_measurements: [{parameter, observable, condition,
// score, spread, text}], summary (one line), lines (the console's sentences)}.
nlohmann::json identifiability(const Posterior& posterior, const IdentifiabilityInput& input);

}  // namespace grancal::calibration
