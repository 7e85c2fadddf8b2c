#pragma once
// Primitive walls: an infinite plane and a finite cylinder (inner surface with end discs).
// Each may spin about its own axis; the spin rate ramps linearly from zero over ramp_time.
#include "grancal/core/vec3.hpp"

namespace grancal {

// Angular speed about a wall's axis, ramped linearly from omega_from at start_time to omega
// over ramp_time: omega(t) = omega_from + (omega - omega_from) min(1, s / ramp_time), with
// s = max(t - start_time, 0). From rest at t = 0 by default; a later stage of a drum's
// speed ladder starts from the stage before it (drum/speed_ladder.hpp).
struct Spin {
  double omega = 0.0;       // [rad/s], right-handed about the wall's axis
  double ramp_time = 0.0;   // [s], 0 = full speed at once
  double omega_from = 0.0;  // [rad/s] before and at start_time
  double start_time = 0.0;  // [s]
  double omega_at(double t) const {
    const double s = t > start_time ? t - start_time : 0.0;
    return (ramp_time > 0.0 && s < ramp_time) ? omega_from + (omega - omega_from) * s / ramp_time : omega;
  }
};

// The spin continued from t0 on: from its angular speed at t0, ramped to omega over ramp_time.
inline Spin continued(const Spin& s, double t0, double omega, double ramp_time) {
  return {omega, ramp_time, s.omega_at(t0), t0};
}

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
