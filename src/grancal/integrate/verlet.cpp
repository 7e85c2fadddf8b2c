#include "grancal/integrate/verlet.hpp"

#include <algorithm>

namespace grancal {

double verlet_kick_drift(ParticleStore& p, double dt, const std::vector<Vec3>& reference) {
  const int n = p.size();
  const double half = 0.5 * dt;
  double max_d2 = 0.0;
  const bool track = reference.size() == p.x.size();
#pragma omp parallel for schedule(static) reduction(max : max_d2) if (n > 2000)
  for (int i = 0; i < n; ++i) {
    p.v[i] += p.f[i] * (half * p.inv_mass[i]);
    p.w[i] += p.t[i] * (half * p.inv_inertia[i]);
    p.x[i] += p.v[i] * dt;
    if (track) max_d2 = std::max(max_d2, norm2(p.x[i] - reference[i]));
  }
  return track ? max_d2 : 1e300;
}

void verlet_kick(ParticleStore& p, double dt) {
  const int n = p.size();
  const double half = 0.5 * dt;
#pragma omp parallel for schedule(static) if (n > 2000)
  for (int i = 0; i < n; ++i) {
    p.v[i] += p.f[i] * (half * p.inv_mass[i]);
    p.w[i] += p.t[i] * (half * p.inv_inertia[i]);
  }
}

}  // namespace grancal
