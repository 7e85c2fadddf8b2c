#pragma once
// Filling: particles placed without overlap on a jittered lattice in the lowest part of the
// drum (seconds of set-up, not simulated minutes of pouring), then settled under gravity.
#include <cstdint>

#include "grancal/drum/setup.hpp"
#include "grancal/sim/state.hpp"

namespace grancal::drum {

// Places setup.particle_count particles, sizes and types drawn by number fraction with the
// case seed (arrangement "segregated_halves": the first type on the -u half of the cross
// section, u horizontal across the axis). Throws InputError at the fill target if the drum
// cannot hold them.
void place_particles(const DrumSetup& setup, State& state);
// The same fit check alone (make_setup calls it, so a bad fill is refused before any work).
void check_fill_fits(const DrumSetup& setup);

// Bulk fill fraction of a settled bed: the area of the drum cross-section below the bed's
// surface (median height of the top 2% of particles plus their radius), over the whole
// cross-section.
double settled_fill_fraction(const DrumSetup& setup, const ParticleStore& p);

// Height (along "up", from the drum centre) of the chord below which the drum cross-section
// holds the fraction f of its area: solves R^2 acos(-z/R) + z sqrt(R^2 - z^2) = f pi R^2.
double level_for_fill(double drum_radius, double f);
// Flags the particles whose top lies above `level` (same measure as settled_fill_fraction).
std::vector<std::uint8_t> particles_above(const DrumSetup& setup, const ParticleStore& p, double level);

}  // namespace grancal::drum
