#pragma once
// The engine benchmark's workload: a bed of the thesis's sugar spheres (radius 0.53 mm,
// Hertz + history + EPSD2, mu 0.5, mu_r 1.0, e 0.16, Y 4.5e8 Pa, nu 0.252, 1570 kg/m3)
// at 30% fill in a closed cylinder (depth = radius) rotating at 30 rpm about a horizontal axis.
// The drum is either the analytic cylinder (CylinderWall) or the same drum triangulated
// (mesh::make_drum, 72 segments, closed ends) as a rotating mesh wall.
#include <cstdint>
#include <string>

#include "grancal/model/model.hpp"
#include "grancal/sim/state.hpp"

namespace grancal {

struct DrumBedOptions {
  int particles = 20000;
  double radius = 0.53e-3;
  double fill = 0.30;           // bulk volume / drum volume (bulk solid fraction taken as 0.6)
  double rpm = 30.0;
  double dt = 1e-6;
  double skin_over_radius = 0.1;
  int soft_settle_steps = 10000;  // steps with 100x softer spheres at 10x the timestep (then 1/16 of
                                  // that at each 2x stiffening stage)
  int settle_steps = 3000;        // then steps with the real stiffness before the drum starts turning
  std::uint64_t seed = 1;
  bool mesh_walls = false;        // the drum as a triangle mesh instead of the analytic cylinder
};

struct DrumBed {
  Model model;
  State state;
  double drum_radius = 0.0;
  double drum_depth = 0.0;
};

// Particles on a jittered simple-cubic lattice (spacing 2.1 R) in the lowest part of the drum,
// settled with the drum at rest: first with 100x softer spheres at a 10x timestep (the bed
// collapses into a random dense packing in few steps), stiffened 2x per stage, then with the
// real stiffness; the drum then spins at rpm. With mesh_walls the lattice keeps clear of the
// polygon's flat sides (inscribed radius R cos(pi / segments)), and the clock is reset to 0
// when the drum starts turning (a mesh's angle is a function of time from 0).
DrumBed make_drum_bed(const DrumBedOptions& opt);

struct BenchResult {
  int particles = 0;
  int threads = 0;
  std::int64_t steps = 0;
  double wall_s = 0.0;
  double particle_steps_per_s = 0.0;
  double contacts_per_particle = 0.0;  // particle-particle plus wall contacts, at the end
  std::int64_t neighbor_builds = 0;    // during the timed steps
};

// Runs `steps` steps (after `warmup` untimed ones) on the bed with `threads` OpenMP threads.
BenchResult time_steps(DrumBed& bed, int threads, std::int64_t steps, std::int64_t warmup);

}  // namespace grancal
