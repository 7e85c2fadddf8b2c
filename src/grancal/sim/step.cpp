#include "grancal/sim/step.hpp"

#include <cmath>
#include <fmt/format.h>

#include "grancal/core/error.hpp"
#include "grancal/integrate/verlet.hpp"

namespace grancal {

void step(const Model& model, State& s) {
  if (!s.forces_valid) compute_forces(model, s, false);  // forces at the start, histories not advanced
  const double dt = model.dt;
  const double d2 = verlet_kick_drift(s.particles, dt, s.neighbor.x_at_build, s.neighbor.work);
  s.time += dt;
  const double half_skin = 0.5 * model.neighbor.skin;
  if (s.neighbor.dirty || model.neighbor.rebuild_every_step || d2 > half_skin * half_skin)
    rebuild_neighbors(model, s);
  compute_forces_and_kick(model, s);  // forces, then the second half-kick on each thread's own slots
  ++s.step;
  if (s.step % 1000 == 0) check_health(s);
}

void run_steps(const Model& model, State& s, std::int64_t steps) {
  for (std::int64_t k = 0; k < steps; ++k) step(model, s);
}

void check_health(const State& s) {
  const ParticleStore& p = s.particles;
  for (int i = 0; i < p.size(); ++i)
    if (!isfinite(p.x[i]) || !isfinite(p.v[i]) || !isfinite(p.w[i]))
      throw Error(fmt::format("numerical blow-up: particle id {} has a non-finite position or velocity at step {} "
                              "(t = {:.6g} s); the timestep is probably too large for the stiffness",
                              p.id[i], s.step, s.time));
}

double translational_energy(const ParticleStore& p) {
  double e = 0.0;
  for (int i = 0; i < p.size(); ++i) e += 0.5 * p.mass[i] * norm2(p.v[i]);
  return e;
}

double rotational_energy(const ParticleStore& p) {
  double e = 0.0;
  for (int i = 0; i < p.size(); ++i) e += 0.5 / p.inv_inertia[i] * norm2(p.w[i]);
  return e;
}

}  // namespace grancal
