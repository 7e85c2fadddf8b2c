#pragma once
// Turning the whole state rigidly about an axis: what a drum case's start tilt does to its
// settled bed (rotation.start_tilt_deg, drum/run.cpp). Every vector of the state turns with
// the particles: positions about the axis, velocities, spins and the contact histories (the
// tangential and rolling springs of PHYSICS.md are vectors in the world frame, so a rigid
// turn of the contact turns them); the forces are derived, and recomputed. Distances
// between particles and to any wall that is symmetric about the axis are unchanged, so every
// contact keeps its overlap and its history; mesh walls must be turned with the particles by the caller (their
// motion's start_angle), or stay only where they are symmetric about the axis.
#include "grancal/core/vec3.hpp"
#include "grancal/sim/state.hpp"

namespace grancal {

// Turns the state by `angle` [rad] about the line through `point` along the unit vector
// `axis` (right-handed). The neighbour list is rebuilt before the next force evaluation
// (histories carried over) and the forces are recomputed.
void turn_rigidly(State& state, const Vec3& point, const Vec3& axis, double angle);

}  // namespace grancal
