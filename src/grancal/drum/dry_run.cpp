#include "grancal/drum/dry_run.hpp"

#include <chrono>
#include <cmath>
#include <cstdint>
#include <omp.h>

#include "grancal/drum/fill.hpp"
#include "grancal/drum/settling.hpp"
#include "grancal/sim/step.hpp"

namespace grancal::drum {

namespace {

// The fill falls for fall_s at the first settling stage's stiffness and step (settling.hpp),
// where its packing forms, and the rate is measured as it goes on settling there: the
// freshly placed loose fill touches almost nothing (on the sugar drum it stepped at 87.6 M
// particle-steps/s where the flowing bed runs at 16-19 M, docs/PERFORMANCE.md), and at the
// case's own stiffness the soft stage's overlaps would blow the bed apart (the run relaxes
// them in two more stages). A step's cost depends on the contacts and the list, not on the
// stiffness.
constexpr double fall_s = 0.06;

Model falling_model(const DrumSetup& s) { return resting_model(s, settle_stages(s.spec.settling.stiffness_factor).front()); }

}  // namespace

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

  if (measure_s <= 0.0) return e;  // the arithmetic alone: no rate, no wall time
  using Clock = std::chrono::steady_clock;
  State state;
  place_particles(setup, state);
  const Model model = falling_model(setup);
  const auto fall_start = Clock::now();
  run_steps(model, state, static_cast<std::int64_t>(std::ceil(fall_s / model.dt)));
  e.fall_wall_s = std::chrono::duration<double>(Clock::now() - fall_start).count();
  const auto t0 = Clock::now();
  double done = 0, elapsed = 0;
  while (elapsed < measure_s && done < 5e8) {
    for (int k = 0; k < 10; ++k) step(model, state);
    done += 10.0 * state.particles.size();
    elapsed = std::chrono::duration<double>(Clock::now() - t0).count();
  }
  e.rate = elapsed > 0 ? done / elapsed : 0;
  e.contacts_per_particle = state.particles.size() > 0 ? static_cast<double>(state.contact_count()) / state.particles.size() : 0.0;
  e.wall_s = e.rate > 0 ? e.particle_steps / e.rate : 0;
  return e;
}

}  // namespace grancal::drum
