#pragma once
// The drum's cross-section frame. The drum is a cylinder of `radius` about the unit `axis`
// through `center`; measurements happen in the plane normal to the axis, with
//   up         = -gravity projected onto that plane (normalised),
//   horizontal = axis x up,
// so that a point p has plane coordinates u = (p - c).horizontal, v = (p - c).up and axial
// coordinate s = (p - c).axis. For the thesis's sugar drum (axis y, gravity -z) that is
// u = x, v = z.
#include "grancal/core/vec3.hpp"

namespace grancal::analysis {

struct DrumGeometry {
  Vec3 center{};
  Vec3 axis{0, 1, 0};  // normalised by DrumFrame
  double radius = 0;   // m
  double depth = 0;    // axial length L in m (end walls at s = +-L/2); 0 = unknown: taken from the particles
  Vec3 gravity_direction{0, 0, -1};
};

struct PlanePoint {
  double u = 0, v = 0, s = 0;
};

class DrumFrame {
 public:
  // Throws grancal::ParameterError for radius <= 0, depth < 0, a zero axis or a gravity
  // direction parallel to the axis.
  explicit DrumFrame(const DrumGeometry& geometry);

  PlanePoint project(const Vec3& p) const {
    const Vec3 d = p - center_;
    return {dot(d, horizontal_), dot(d, up_), dot(d, axis_)};
  }
  // In-plane components (u, v) of a vector (velocity); the axial part is dropped.
  PlanePoint project_direction(const Vec3& w) const { return {dot(w, horizontal_), dot(w, up_), dot(w, axis_)}; }

  const Vec3& center() const { return center_; }
  const Vec3& axis() const { return axis_; }
  const Vec3& up() const { return up_; }
  const Vec3& horizontal() const { return horizontal_; }
  double radius() const { return radius_; }
  double depth() const { return depth_; }

 private:
  Vec3 center_, axis_, up_, horizontal_;
  double radius_, depth_;
};

}  // namespace grancal::analysis
