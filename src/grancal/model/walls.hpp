#pragma once
// Primitive walls: an infinite plane and a finite cylinder (inner surface with end discs).
// Each may spin about its own axis; the spin rate ramps linearly from zero over ramp_time.
#include "grancal/core/vec3.hpp"

namespace grancal {

// Angular speed about a wall's axis: omega(t) = omega * min(1, t / ramp_time).
struct Spin {
  double omega = 0.0;      // [rad/s], right-handed about the wall's axis
  double ramp_time = 0.0;  // [s], 0 = full speed at once
  double omega_at(double t) const { return (ramp_time > 0.0 && t < ramp_time) ? omega * t / ramp_time : omega; }
};

// Particles live on the side the unit normal points to. Spins about the normal through point.
struct PlaneWall {
  Vec3 point;
  Vec3 normal{0.0, 0.0, 1.0};
  int type = 0;
  Spin spin;
};

// Particles live inside: |radial| < radius and |axial| < half_length (with caps).
struct CylinderWall {
  Vec3 center;                 // middle of the axis segment
  Vec3 axis{0.0, 1.0, 0.0};    // unit
  double radius = 0.0;
  double half_length = 0.0;
  bool caps = true;            // closed by discs at both ends
  int type = 0;
  Spin spin;
};

// A wall contact slot: each wall feature that can touch a particle has its own history slot.
// Planes have one (the plane); cylinders three (side, cap at -L/2, cap at +L/2).
inline constexpr int cylinder_slots = 3;

}  // namespace grancal
