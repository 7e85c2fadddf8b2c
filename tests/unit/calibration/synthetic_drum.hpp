#pragma once
// A formula standing in for the DEM drum in the calibration tests: the dynamic angle of repose
// (deg) as a smooth function of sliding friction mu, rolling friction mu_r and drum speed
// (rpm), increasing in both frictions and in speed. Sliding friction matters most at low
// speed, rolling friction adds a rise with speed, so that five speeds pin down both
// coefficients (the least-determined direction of the fit is 2.6 times softer than the best).
#include <cmath>
#include <vector>

namespace grancal::calibration::testing {

inline double synthetic_angle(double mu, double mu_r, double rpm) {
  return 10.0 + 0.35 * rpm + 18.0 * (1.0 - std::exp(-3.0 * mu)) * (1.5 - rpm / 50.0) + 0.2 * mu_r * rpm;
}

inline const std::vector<double> drum_speeds = {10, 20, 30, 40, 50};
inline constexpr double true_mu = 0.62, true_mu_r = 0.37;  // the "real material"
inline constexpr double measured_sigma = 0.3;                // deg, 1 sigma of each measured angle

// Sum over speeds of squared normalised errors against angles "measured" at (true_mu, true_mu_r).
inline double synthetic_objective(double mu, double mu_r) {
  double j = 0;
  for (double rpm : drum_speeds) {
    const double z = (synthetic_angle(mu, mu_r, rpm) - synthetic_angle(true_mu, true_mu_r, rpm)) / measured_sigma;
    j += z * z;
  }
  return j;
}

}  // namespace grancal::calibration::testing
