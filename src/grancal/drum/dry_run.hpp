#pragma once
// `grancal run --dry-run` / `calibrate --dry-run`: the work a run will do, in particle-steps,
// and the wall time that takes at the engine rate measured on this machine, before any of it.
// The rate is measured by stepping the case's own freshly placed fill for about
// `measure_s` seconds (the bed is then still loose: fewer contacts than the settled, flowing
// bed, so the estimate leans short).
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
  int threads = 0;
  double wall_s = 0;           // particle_steps / rate
};

// from_bed: no fill or settling; settle_only: no rotation. threads <= 0: OpenMP default.
RunEstimate estimate_run(const DrumSetup& setup, bool from_bed, bool settle_only, int threads, double measure_s = 2.0);

}  // namespace grancal::drum
