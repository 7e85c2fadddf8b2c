#pragma once
// Materials (particle and wall types) and the coefficients of a type pair, as the user gives
// them. A wall is a type too: it has a Young's modulus and Poisson ratio (PHYSICS.md,
// "Effective properties"); its density is unused.
#include <string>

namespace grancal {

struct Material {
  std::string name;
  double density = 0.0;         // rho [kg/m^3]
  double youngs_modulus = 0.0;  // Y [Pa]
  double poisson_ratio = 0.0;   // nu [-]
  bool is_wall = false;         // walls need no density
};

struct PairCoefficients {
  double restitution = 0.0;  // e in (0, 1]
  double mu = 0.0;           // sliding (Coulomb) friction
  double mu_r = 0.0;         // rolling friction
};

// Throws ParameterError naming the material and the offending value.
void validate(const Material& m);
void validate(const PairCoefficients& p, const std::string& pair_name);

}  // namespace grancal
