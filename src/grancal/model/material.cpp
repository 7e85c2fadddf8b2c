#include "grancal/model/material.hpp"

#include <cmath>

#include "grancal/core/error.hpp"

namespace grancal {

void validate(const Material& m) {
  const std::string prefix = "material '" + m.name + "' ";
  if (!m.is_wall) require_positive(prefix + "density", m.density);
  require_positive(prefix + "youngs_modulus", m.youngs_modulus);
  if (!std::isfinite(m.poisson_ratio) || !(m.poisson_ratio > -1.0 && m.poisson_ratio < 0.5))
    throw ParameterError(prefix + "poisson_ratio", m.poisson_ratio, "a value in (-1, 0.5)");
}

void validate(const PairCoefficients& p, const std::string& pair_name) {
  const std::string prefix = "pair " + pair_name + " ";
  require_in_half_open(prefix + "restitution", p.restitution, 0.0, 1.0);
  require_non_negative(prefix + "mu", p.mu);
  require_non_negative(prefix + "mu_r", p.mu_r);
}

}  // namespace grancal
