#pragma once
// Filling: the particles placed without overlap in the lower part of the drum (seconds of
// set-up, not simulated minutes of pouring), then settled under gravity (drum/run.cpp).
//
// The placement is a random loose packing: random sequential addition at a solid fraction
// of loose_solid_fraction in a region with a flat top, so that the settling bed falls,
// collapses and packs as a poured bed packs (a lattice start is stable enough that high
// friction locks it loose). A fill too dense for that (more than max_loose_solid_fraction
// of the drum) falls back to a jittered lattice of spacing 2.1 r_max.
#include <cstdint>
#include <vector>

#include "grancal/drum/setup.hpp"
#include "grancal/sim/state.hpp"

namespace grancal::drum {

inline constexpr double loose_solid_fraction = 0.30;      // of the placement region
inline constexpr double max_loose_solid_fraction = 0.35;  // random sequential addition jams near 0.38

struct Placement {
  enum class Method { loose_random, lattice };
  Method method = Method::loose_random;
  double solid_fraction = 0.0;  // of the placement region (lattice: of the whole drum)
  double top_height = 0.0;      // loose: the region's top above the drum centre [m]; lattice: NaN
};

// Places setup.particle_count particles, sizes and types drawn by number fraction with the
// case seed (arrangement "segregated_halves": the first type on the -u side of the cross
// section, u horizontal across the axis, the split sized by the types' solid volumes).
// Throws InputError at the fill target if the drum cannot hold them.
Placement place_particles(const DrumSetup& setup, State& state);
// The same fit check alone (make_setup calls it, so a bad fill is refused before any work).
void check_fill_fits(const DrumSetup& setup);

// The height (along "up", from the drum centre) of a settled bed's equivalent flat surface,
// from the solid-fraction profile of a central column (|u| < R/3, 2 diameters from the end
// walls; slabs of d/4, each sphere's volume split between slabs exactly): the bed's own solid
// fraction phi is measured from one diameter above the column's bottom to 3 diameters below
// the highest slab still at half the profile's plateau (its 90th percentile); the material
// above that reference height, spread at phi, sets the surface. Mass-conserving: it reads
// neither the grains poking out of the surface nor those climbing the walls (the top 2 %
// of particles, the earlier estimate, read 0.36 for a bed whose surface lies at 0.30). A bed
// too shallow or sparse for a profile falls back to that earlier estimate.
double settled_surface_height(const DrumSetup& setup, const ParticleStore& p);
// Bulk fill fraction of a settled bed: the area of the drum cross-section below that
// surface, over the whole cross-section.
double settled_fill_fraction(const DrumSetup& setup, const ParticleStore& p);
// Solid fraction of a settled bed: the particles' volume over the bulk volume below that
// surface (fill fraction times the drum's volume).
double bed_solid_fraction(const DrumSetup& setup, const ParticleStore& p);

// Height (along "up", from the drum centre) of the chord below which the drum cross-section
// holds the fraction f of its area: solves R^2 acos(-z/R) + z sqrt(R^2 - z^2) = f pi R^2.
double level_for_fill(double drum_radius, double f);
// Flags the particles whose top lies above `level` (same measure as settled_fill_fraction).
std::vector<std::uint8_t> particles_above(const DrumSetup& setup, const ParticleStore& p, double level);

}  // namespace grancal::drum
