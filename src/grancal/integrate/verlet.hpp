#pragma once
// Velocity Verlet for translation and rotation of spheres (LIGGGHTS nve/sphere, PHYSICS.md
// "Time integration"):  v += (dt/2) F/m,  w += (dt/2) T/I,  x += dt v;  forces;  v += (dt/2) F/m,
// w += (dt/2) T/I,  with I = (2/5) m R^2.
#include <span>
#include <vector>

#include "grancal/particles/particle_store.hpp"

namespace grancal {

// First half-kick and drift. Returns the largest squared displacement from reference[i]
// (the positions at the last neighbour-list build), for the skin rule. work: the per-slot
// work prefix of the force evaluation (core/work_split.hpp), so that each thread integrates
// the particles it evaluates; empty: equal parts.
double verlet_kick_drift(ParticleStore& p, double dt, const std::vector<Vec3>& reference, std::span<const double> work = {});

// Second half-kick with the new forces and torques.
void verlet_kick(ParticleStore& p, double dt, std::span<const double> work = {});

// The half-kick of slots [lo, hi): v += (dt/2) F/m, w += (dt/2) T/I (half = dt/2). The force
// evaluation calls it on each thread's own slots as soon as their forces are complete
// (sim/forces.cpp), which saves the step a pass over the particles and a thread barrier.
inline void verlet_kick_range(ParticleStore& p, double half, int lo, int hi) {
  for (int i = lo; i < hi; ++i) {
    p.v[i] += p.f[i] * (half * p.inv_mass[i]);
    p.w[i] += p.t[i] * (half * p.inv_inertia[i]);
  }
}

}  // namespace grancal
