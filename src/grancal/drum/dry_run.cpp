#include "grancal/drum/dry_run.hpp"

#include <chrono>
#include <cmath>
#include <omp.h>

#include "grancal/drum/fill.hpp"
#include "grancal/drum/settling.hpp"
#include "grancal/sim/step.hpp"

namespace grancal::drum {

RunEstimate estimate_run(const DrumSetup& setup, bool from_bed, bool settle_only, int threads, double measure_s) {
  if (threads > 0) omp_set_num_threads(threads);
  RunEstimate e;
  e.threads = omp_get_max_threads();
  e.placed = setup.particle_count;
  e.rotating = setup.level_to_target
                   ? static_cast<std::int64_t>(std::llround(static_cast<double>(setup.particle_count) / DrumSetup::overfill_factor))
                   : setup.particle_count;
  const double dt = setup.timestep.dt;
  if (!from_bed) e.settle_steps = settle_steps_upper_bound(dt, setup.spec.settling.max_time_s, setup.spec.settling.stiffness_factor,
                                                  setup.level_to_target);
  if (!settle_only) e.rotate_steps = std::ceil(setup.rotation_time / dt);
  e.particle_steps = e.settle_steps * static_cast<double>(e.placed) + e.rotate_steps * static_cast<double>(e.rotating);

  State state;
  place_particles(setup, state);
  const Model model = resting_model(setup);
  using Clock = std::chrono::steady_clock;
  for (int k = 0; k < 5; ++k) step(model, state);  // first list build and allocations, untimed
  const auto t0 = Clock::now();
  double done = 0, elapsed = 0;
  while (elapsed < measure_s && done < 5e8) {
    for (int k = 0; k < 10; ++k) step(model, state);
    done += 10.0 * state.particles.size();
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  e.rate = elapsed > 0 ? done / elapsed : 0;
  e.wall_s = e.rate > 0 ? e.particle_steps / e.rate : 0;
  return e;
}

}  // namespace grancal::drum
