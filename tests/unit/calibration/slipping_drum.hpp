#pragma once
// A stand-in for the DEM drum with the feature that defeats smooth surrogates: a slipping
// onset. Below a critical sliding friction mu_c(mu_r) = 0.25 + 0.1 mu_r the bed slides on the
// wall as a block (regime "slipping") and its angle barely depends on either friction; above
// it the angle jumps by ~8-20 deg and rises with rolling friction (more at high speed) and
// with sliding friction (saturating, and more at low speed), so that five speeds separate the
// two where the bed holds. The shapes copy what the quick-drum runs show
// (examples/README.md: 35 deg slipping, 49-52 deg once the bed holds); the numbers are ours.
#include <cmath>
#include <vector>

#include "grancal/calibration/surrogate.hpp"
#include "grancal/core/random.hpp"

namespace grancal::calibration::testing {

inline double slip_onset(double mu_r) { return 0.25 + 0.1 * mu_r; }
inline bool slips(double mu, double mu_r) { return mu < slip_onset(mu_r); }

// params = {mu_r, mu}; the long-run angle (deg) at drum speed rpm
inline double slipping_drum_angle(double mu_r, double mu, double rpm) {
  if (slips(mu, mu_r)) return 30.0 + 4.0 * mu + 0.02 * rpm;
  return 36.0 + mu_r * (8.0 + 0.15 * rpm) + 8.0 * (1.0 - std::exp(-(mu - slip_onset(mu_r)) / 0.15)) * (1.5 - rpm / 50.0) +
         0.05 * rpm;
}

// One "simulation": the angle plus scatter of sd `noise`, with that standard error.
inline SimulatedValue simulate(const std::vector<double>& params, double rpm, double noise, Random& rng, int run) {
  SimulatedValue v;
  v.params = params;
  v.condition = rpm;
  v.value = slipping_drum_angle(params[0], params[1], rpm) + rng.normal(0.0, noise);
  v.standard_error = noise;
  v.slipping = slips(params[1], params[0]);
  v.run = run;
  return v;
}

}  // namespace grancal::calibration::testing
