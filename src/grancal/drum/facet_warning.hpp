#pragma once
// The warning of a run whose bed slides on a faceted mesh drum. Near the onset of wall slip
// the kinks between the facets grip the bed: the thesis's sugar drum at mu 0.25 comes to rest
// on the smooth (analytic) cylinder but keeps creeping on a 72-segment mesh, in grancal as in
// LIGGGHTS (docs/VALIDATION.md, "Drum walls at the slip onset"). So where the bed slides,
// the result depends on the mesh's resolution, and the run says so.
#include <optional>
#include <string>

#include "grancal/analysis/regime.hpp"
#include "grancal/drum/setup.hpp"

namespace grancal::drum {

// Wall slip (analysis/regime.hpp: 0 carried by the wall, 1 at rest) from which the bed slides
// on the wall: the regime classification's threshold of a slipping bed (the flowing beds of
// the validation stay at 0.10-0.16; beds of a few layers read higher, their flowing layer
// touches much of the wall band).
inline const double facet_grip_wall_slip = analysis::RegimeThresholds{}.slipping_wall_slip;

// The warning text, or nothing: none for analytic walls, for meshes whose side has no
// kinks, or for a bed below facet_grip_wall_slip (or an unknown wall slip, NaN).
std::optional<std::string> facet_grip_warning(const DrumSetup& setup, double wall_slip);

}  // namespace grancal::drum
