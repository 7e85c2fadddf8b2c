#pragma once
// `grancal run --dry-run` / `calibrate --dry-run`: the work a run will do, in particle-steps,
// and the wall time that takes at the engine rate measured on this machine, before any of it.
// The rate is measured by stepping the case's own fill for about `measure_s` seconds as it
// falls and packs at the first settling stage's stiffness and step, after 0.06 s of the fall
// (dry_run.cpp): the freshly placed loose fill touches almost nothing, and its rate was 5x
// that of the flowing bed.
#include <cstdint>

#include "grancal/drum/setup.hpp"

namespace grancal::drum {

struct RunEstimate {
  std::int64_t placed = 0;     // particles placed by the fill
  std::int64_t rotating = 0;   // particles in the rotation (after levelling to the fill target)
  double settle_steps = 0;     // at most: settling stops early once the bed is at rest
  double rotate_steps = 0;
  double particle_steps = 0;   // settle + rotation, at most
  double rate = 0;             // measured particle-steps per second
  double fall_wall_s = 0;      // the fall before the measurement
  double contacts_per_particle = 0;  // contacts (pair and wall, each once) per particle at the end of the measurement
  int threads = 0;
  double wall_s = 0;           // particle_steps / rate
};

// from_bed: no fill or settling; settle_only: no rotation. threads <= 0: OpenMP default.
// measure_s <= 0: the steps and particle-steps only (rate and wall_s 0).
RunEstimate estimate_run(const DrumSetup& setup, bool from_bed, bool settle_only, int threads, double measure_s = 2.0);

}  // namespace grancal::drum
