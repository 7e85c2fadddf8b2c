#pragma once
// The settling's stiffness stages (drum/run.cpp): factors on every Young's modulus
// (resting_model). The loose fill falls and collapses at [settling] stiffness_factor f
// (default 1/100) of the stiffness, with a 1/sqrt(f) times longer step and the case's own
// friction and restitution, so the packing forms there; stages at sqrt(f) and at the case's
// stiffness then relax the overlaps, each held until the bed is quiet again.
// docs/CASE_FILE.md, [settling].
#include <cmath>
#include <vector>

namespace grancal::drum {

inline constexpr int max_settle_stages = 3;
inline constexpr double first_stage_min_s = 0.02;  // the fall: at least this long (or max_time_s)
inline constexpr double stage_min_s = 0.002;       // each later stage: at least this long ...
inline constexpr double stage_max_s = 0.05;        // ... and at most this long
inline constexpr double level_relax_s = 0.02;      // after levelling a fill-fraction target

// The stages' stiffness factors: {f, sqrt(f), 1}, or {1} for f = 1.
inline std::vector<double> settle_stages(double stiffness_factor) {
  if (stiffness_factor >= 1.0) return {1.0};
  return {stiffness_factor, std::sqrt(stiffness_factor), 1.0};
}

// The most steps settling can take at the case's step dt (the first stage until max_time_s,
// each later one stage_max_s, the levelling's relaxation if any).
inline double settle_steps_upper_bound(double dt, double max_time_s, double stiffness_factor, bool levelled) {
  const std::vector<double> stages = settle_stages(stiffness_factor);
  double steps = std::ceil(max_time_s / (dt / std::sqrt(stages.front())));
  for (std::size_t k = 1; k < stages.size(); ++k) steps += std::ceil(stage_max_s / (dt / std::sqrt(stages[k])));
  if (levelled) steps += std::ceil(level_relax_s / dt);
  return steps;
}

}  // namespace grancal::drum
