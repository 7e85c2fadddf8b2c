#include "grancal/model/pair_table.hpp"

#include <cmath>

#include "grancal/core/constants.hpp"

namespace grancal {

PairConstants make_pair_constants(const Material& a, const Material& b, const PairCoefficients& c) {
  PairConstants p;
  const double na = a.poisson_ratio, nb = b.poisson_ratio;
  p.y_star = 1.0 / ((1.0 - na * na) / a.youngs_modulus + (1.0 - nb * nb) / b.youngs_modulus);
  p.g_star = 1.0 / (2.0 * (2.0 - na) * (1.0 + na) / a.youngs_modulus + 2.0 * (2.0 - nb) * (1.0 + nb) / b.youngs_modulus);
  const double log_e = std::log(c.restitution);
  p.beta = log_e / std::sqrt(log_e * log_e + pi * pi);  // the thesis's eq. 14 drops the pi^2
  const double k = -2.0 * std::sqrt(5.0 / 6.0) * p.beta;
  p.damp_n = k * std::sqrt(2.0 * p.y_star);
  p.damp_t = k * std::sqrt(8.0 * p.g_star);
  p.mu = c.mu;
  p.mu_r = c.mu_r;
  return p;
}

}  // namespace grancal
