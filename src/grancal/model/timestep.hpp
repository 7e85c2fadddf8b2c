#pragma once
// Timestep rules (PHYSICS.md, "Timestep"): the Rayleigh time and the Hertz contact duration,
// and the check that refuses a timestep above t_R or with fewer than 10 steps per contact.
#include <string>
#include <vector>

#include "grancal/model/model.hpp"

namespace grancal {

// t_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766), G = Y / (2 (1 + nu))  (thesis eqs. 21, 22)
double rayleigh_time(const Material& m, double radius);

// t_c = 2.87 (m*^2 / (R* Y*^2 u))^(1/5): elastic Hertz contact duration at impact speed u.
double hertz_contact_time(double m_star, double r_star, double y_star, double impact_speed);

struct TimestepReport {
  double dt = 0.0;
  double rayleigh_time = 0.0;       // smallest over particle types
  double contact_time = 0.0;        // shortest over particle-particle and particle-wall pairs
  double impact_speed = 0.0;        // the speed the contact time was evaluated at
  double dt_over_rayleigh() const { return dt / rayleigh_time; }
  double steps_per_contact() const { return contact_time / dt; }
  double recommended_dt() const;    // min(0.2 t_R, t_c / 50)
  std::string describe() const;     // one line for the log
};

// smallest_radius[type] is the smallest particle radius of each particle type (0 = type unused).
TimestepReport assess_timestep(const Model& model, const std::vector<double>& smallest_radius, double impact_speed);

// Throws grancal::Error with the figures unless dt <= t_R and t_c/dt >= 10, or force is set
// (then it only warns).
void enforce_timestep(const TimestepReport& report, bool force);

}  // namespace grancal
