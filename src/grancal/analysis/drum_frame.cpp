#include "grancal/analysis/drum_frame.hpp"

#include <cmath>

#include "grancal/core/error.hpp"

namespace grancal::analysis {

DrumFrame::DrumFrame(const DrumGeometry& g) : center_(g.center), radius_(g.radius), depth_(g.depth) {
  require_positive("drum radius (m)", g.radius);
  require_non_negative("drum depth (m)", g.depth);
  if (!isfinite(g.center)) throw ParameterError("drum center", "must be finite");
  if (!(norm(g.axis) > 0.0) || !isfinite(g.axis)) throw ParameterError("drum axis", "must be a finite non-zero vector");
  axis_ = normalized(g.axis);
  const Vec3 down = g.gravity_direction;
  const Vec3 in_plane_up = -(down - axis_ * dot(down, axis_));
  if (!isfinite(down) || !(norm(in_plane_up) > 1e-9 * (norm(down) + 1e-300))) {
    throw ParameterError("gravity direction", "must be finite and not parallel to the drum axis");
  }
  up_ = normalized(in_plane_up);
  horizontal_ = cross(axis_, up_);
}

}  // namespace grancal::analysis
