#pragma once
// Advancing the state. One step, in order (STYLE.md): first half of velocity Verlet;
// rebuild neighbours if any particle moved more than half the skin (history carried over);
// forces (gravity, particle pairs, walls); second half of velocity Verlet; health check.
#include "grancal/model/model.hpp"
#include "grancal/sim/state.hpp"

namespace grancal {

void step(const Model& model, State& state);
void run_steps(const Model& model, State& state, std::int64_t steps);

// Rebuilds the cell grid and pair list now (re-sorting the arrays when due), carrying over
// the histories of touching pairs.
void rebuild_neighbors(const Model& model, State& state);
// Removes the flagged particles (remove[i] != 0), keeping every other contact's history.
void remove_particles(const Model& model, State& state, const std::vector<std::uint8_t>& remove);
// Forces and torques on every particle at the current positions and velocities. With
// update_history false (the set-up evaluation before a first step, as LIGGGHTS's setup
// pass) the contact histories are read but not advanced.
void compute_forces(const Model& model, State& state, bool update_history = true);
// compute_forces, then the second half-kick of velocity Verlet (integrate/verlet.hpp) with
// the new forces, each thread on its own particles: what step() does after the drift.
void compute_forces_and_kick(const Model& model, State& state);
// Throws grancal::Error naming the particle id, step and time if any position or velocity is
// not finite.
void check_health(const State& state);

// Kinetic energies of the particles.
double translational_energy(const ParticleStore& p);
double rotational_energy(const ParticleStore& p);

}  // namespace grancal
