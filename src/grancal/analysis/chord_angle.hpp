#pragma once
// The chord angle of a free surface (GranuDrum style, ASTM D8648): the inclination of the
// chord between the surface points at u = -D/10 and u = +D/10, i.e. half_width =
// drum_radius / 5 either side of the drum's axis (u = 0). Reported positive, in degrees,
// like measure_angle's. For comparisons with those instruments; grancal's own angle is
// measure_angle's line fit.
// The height at each chord end is the value there of the least-squares line through the
// surface points within +-end_window_radii * R of it (a surface ragged at the grain scale
// would otherwise tilt a chord of 0.4 R by the size of one grain); with fewer than 3 points
// in the window, the profile's linear interpolation (surface_height). On a plane surface
// both give the plane's height; on a curved one the window adds O(window^2 curvature).
#include "grancal/analysis/free_surface.hpp"

namespace grancal::analysis {

inline constexpr double chord_half_width_radii = 0.2;  // D/10 = R/5
inline constexpr double chord_end_window_radii = 0.1;

// Throws grancal::Error if the profile does not reach both chord ends.
double chord_angle_deg(const SurfaceProfile& profile, double drum_radius,
                       double half_width_radii = chord_half_width_radii,
                       double end_window_radii = chord_end_window_radii);

// The height of the surface at u as the chord angle takes it (see above).
double chord_end_height(const SurfaceProfile& profile, double u, double window);

}  // namespace grancal::analysis
