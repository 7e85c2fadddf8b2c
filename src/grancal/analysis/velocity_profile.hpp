#pragma once
// Velocity profile along the normal to the fitted free surface through the drum centre,
// and the active (flowing) layer thickness.
// Coordinates: t = downhill unit tangent of the fitted line, n = its upward unit normal.
// A particle's depth is its distance below the line along -n; particles whose position
// along t is within strip_half_width_diameters * d of the centre's normal, away from the
// end walls as in free_surface.hpp, are binned by depth (bins of bin_width_diameters * d,
// starting one bin above the line). Each bin holds the mean velocity along t (downhill > 0).
// Active layer thickness: the depth, below the surface line, at which the mean downhill
// velocity first changes sign (linear interpolation between bin centres), i.e. the
// flowing layer above the bed that the wall carries upward. NaN if it never changes sign.
#include <cstddef>
#include <vector>

#include "grancal/analysis/angle.hpp"
#include "grancal/analysis/drum_frame.hpp"
#include "grancal/io/snapshot.hpp"

namespace grancal::analysis {

struct ProfileSettings {
  double bin_width_diameters = 1.0;
  double strip_half_width_diameters = 3.0;
  double end_wall_exclusion_diameters = 2.0;
  std::size_t min_bin_count = 3;  // emptier bins are dropped
};

struct VelocityProfile {
  std::vector<double> depth;     // bin centres, m below the surface line (negative: above)
  std::vector<double> velocity;  // mean downhill velocity, m/s
  std::vector<std::size_t> count;
  double active_layer_thickness = 0;  // m, NaN when undetermined
  double surface_speed = 0;           // mean downhill velocity of the shallowest bin at depth >= 0
};

VelocityProfile measure_velocity_profile(const io::Snapshot& snapshot, const DrumFrame& frame,
                                         const AngleMeasurement& angle, const ProfileSettings& settings = {});

}  // namespace grancal::analysis
