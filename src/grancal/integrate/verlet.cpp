#include "grancal/integrate/verlet.hpp"

#include <omp.h>

#include <algorithm>

#include "grancal/core/work_split.hpp"

namespace grancal {

double verlet_kick_drift(ParticleStore& p, double dt, const std::vector<Vec3>& reference, std::span<const double> work) {
  const int n = p.size();
  const double half = 0.5 * dt;
  double max_d2 = 0.0;
  const bool track = reference.size() == p.x.size();
#pragma omp parallel reduction(max : max_d2) if (n > 2000)
  {
    const auto [lo, hi] = split_by_work(work, n, omp_get_thread_num(), omp_get_num_threads());
    for (int i = lo; i < hi; ++i) {
      p.v[i] += p.f[i] * (half * p.inv_mass[i]);
      p.w[i] += p.t[i] * (half * p.inv_inertia[i]);
      p.x[i] += p.v[i] * dt;
      if (track) max_d2 = std::max(max_d2, norm2(p.x[i] - reference[i]));
    }
  }
  return track ? max_d2 : 1e300;
}

void verlet_kick(ParticleStore& p, double dt, std::span<const double> work) {
  const int n = p.size();
  const double half = 0.5 * dt;
#pragma omp parallel if (n > 2000)
  {
    const auto [lo, hi] = split_by_work(work, n, omp_get_thread_num(), omp_get_num_threads());
    verlet_kick_range(p, half, lo, hi);
  }
}

}  // namespace grancal
