#include "grancal/model/timestep.hpp"

#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/core/log.hpp"

namespace grancal {

double rayleigh_time(const Material& m, double radius) {
  const double g = m.youngs_modulus / (2.0 * (1.0 + m.poisson_ratio));
  return pi * radius * std::sqrt(m.density / g) / (0.1631 * m.poisson_ratio + 0.8766);
}

double hertz_contact_time(double m_star, double r_star, double y_star, double impact_speed) {
  return 2.87 * std::pow(m_star * m_star / (r_star * y_star * y_star * impact_speed), 0.2);
}

double TimestepReport::recommended_dt() const { return std::min(0.2 * rayleigh_time, contact_time / 50.0); }

std::string TimestepReport::describe() const {
  return fmt::format("timestep {:.3g} s = {:.1f}% of the Rayleigh time {:.3g} s; Hertz contact time {:.3g} s at {:.3g} m/s "
                     "= {:.1f} steps per contact (at least 10 required; 20% of Rayleigh and 50 per contact, "
                     "dt {:.3g} s, recommended for accuracy)",
                     dt, 100.0 * dt_over_rayleigh(), rayleigh_time, contact_time, impact_speed, steps_per_contact(),
                     recommended_dt());
}

TimestepReport assess_timestep(const Model& model, const std::vector<double>& smallest_radius, double impact_speed) {
  require_positive("impact speed", impact_speed);
  TimestepReport r;
  r.dt = model.dt;
  r.impact_speed = impact_speed;
  r.rayleigh_time = std::numeric_limits<double>::infinity();
  r.contact_time = std::numeric_limits<double>::infinity();
  const int types = model.type_count();
  auto mass = [&](int t, double radius) { return model.materials[t].density * 4.0 / 3.0 * pi * radius * radius * radius; };
  for (int a = 0; a < types && a < static_cast<int>(smallest_radius.size()); ++a) {
    const double ra = smallest_radius[a];
    if (model.materials[a].is_wall || ra <= 0.0) continue;
    r.rayleigh_time = std::min(r.rayleigh_time, rayleigh_time(model.materials[a], ra));
    for (int b = 0; b < types; ++b) {
      if (!model.has_pair(a, b)) continue;
      const double y_star = model.pairs(a, b).y_star;
      if (model.materials[b].is_wall) {  // wall: R* = R_i, m* = m_i
        r.contact_time = std::min(r.contact_time, hertz_contact_time(mass(a, ra), ra, y_star, impact_speed));
      } else if (b < static_cast<int>(smallest_radius.size()) && smallest_radius[b] > 0.0) {
        const double rb = smallest_radius[b];
        const double ma = mass(a, ra), mb = mass(b, rb);
        r.contact_time = std::min(r.contact_time, hertz_contact_time(ma * mb / (ma + mb), ra * rb / (ra + rb), y_star, impact_speed));
      }
    }
  }
  if (!std::isfinite(r.rayleigh_time)) throw Error("timestep check: no particle type has particles");
  return r;
}

void enforce_timestep(const TimestepReport& r, bool force) {
  std::string problem;
  if (r.dt > r.rayleigh_time)
    problem = fmt::format("dt = {:.3g} s is above the Rayleigh time {:.3g} s ({:.0f}%)", r.dt, r.rayleigh_time, 100.0 * r.dt_over_rayleigh());
  else if (r.steps_per_contact() < 10.0)
    problem = fmt::format("dt = {:.3g} s gives only {:.1f} steps per Hertz contact ({:.3g} s at {:.3g} m/s); at least 10 are needed",
                          r.dt, r.steps_per_contact(), r.contact_time, r.impact_speed);
  if (problem.empty()) return;
  if (!force) throw Error(problem + fmt::format("; use dt <= {:.3g} s, or force it (at your own risk)", r.recommended_dt()));
  log::warn("{} (forced)", problem);
}

}  // namespace grancal
