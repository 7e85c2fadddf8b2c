#include "grancal/drum/facet_warning.hpp"

#include <cmath>
#include <fmt/format.h>

namespace grancal::drum {

std::optional<std::string> facet_grip_warning(const DrumSetup& setup, double wall_slip) {
  if (!std::isfinite(setup.wall_facet_deg) || !(wall_slip >= facet_grip_wall_slip)) return std::nullopt;
  return fmt::format(
      "the bed slides on the faceted mesh wall (wall slip {:.2f}; 0 = carried by the wall, 1 = at rest): near the "
      "onset of wall slip the kinks between its side facets ({:.3g} deg, about {:.0f} segments) grip the bed, so the "
      "angle and the slip depend on the mesh's resolution. A smooth drum is walls = \"analytic\"; if a mesh must be "
      "used, make it finer. Measured: docs/VALIDATION.md, section \"Drum walls at the slip onset\"; choosing the "
      "walls: docs/CASE_FILE.md, \"Choosing the walls\"",
      wall_slip, setup.wall_facet_deg, 360.0 / setup.wall_facet_deg);
}

}  // namespace grancal::drum
