#pragma once
// Prescribed mesh motions as pure functions of time: static, rotation about an arbitrary
// axis (with an optional linear ramp of the angular speed), linear translation, or both.
// A rotation ramps linearly from omega_from to omega over ramp_time, starting at start_time
// at the angle start_angle: from rest at t = 0 by default, or the next stage of a drum's speed
// ladder (drum/speed_ladder.hpp), which picks up where the stage before it left the wall.
//
// A mesh is described in its body frame (the coordinates it was loaded with, i.e. its
// pose at t = 0). body_to_world(motion, t) maps body coordinates to world coordinates:
//   x_world = R(axis, angle(t)) (x_body - c) + c + v t,
// with c the axis point and v the translation velocity. The engine can either move the
// vertices (move_vertices) or map particles into the body frame (RigidTransform::apply_inverse
// and apply_inverse_to_direction) and query the static mesh there.
#include <span>

#include "grancal/core/vec3.hpp"
#include "grancal/mesh/transform.hpp"

namespace grancal::mesh {

struct MeshMotion {
  Vec3 axis_point{};         // a point on the rotation axis at t = 0 [m]
  Vec3 axis{0.0, 0.0, 1.0};  // unit rotation axis
  double omega = 0.0;        // full angular speed [rad/s], signed, right-hand rule about axis
  double ramp_time = 0.0;    // [s]; the angular speed goes linearly from omega_from to omega over it
  double omega_from = 0.0;   // [rad/s] angular speed up to start_time (the ramp's start)
  double start_time = 0.0;   // [s] when the ramp starts
  double start_angle = 0.0;  // [rad] rotation angle at start_time
  Vec3 velocity{};           // translation velocity [m/s]
};

MeshMotion static_motion();
// Rotation at n rpm (omega = 2 pi n / 60; negative n turns the other way).
MeshMotion rotation_rpm(const Vec3& axis_point, const Vec3& axis, double rpm, double ramp_time = 0.0);
// Rotation with one revolution per period [s] (> 0), counter-clockwise about axis.
MeshMotion rotation_period(const Vec3& axis_point, const Vec3& axis, double period, double ramp_time = 0.0);
MeshMotion translation(const Vec3& velocity);

// The motion's rotation continued from time t0 on: from the angle and angular speed it has at
// t0, ramping linearly to omega over ramp_time (axis, axis point and translation kept).
MeshMotion continued(const MeshMotion& motion, double t0, double omega, double ramp_time);

// Throws ParameterError for non-finite values, a non-unit axis or a negative ramp or start time.
void validate(const MeshMotion& motion);

// With s = max(t - start_time, 0) and T = ramp_time, w0 = omega_from, w = omega:
// angular speed at t: w0 + (w - w0) s / T for s < T, w otherwise (t <= start_time: w0 when T > 0).
double angular_speed(const MeshMotion& motion, double t);
// start_angle plus the exact integral of angular_speed from start_time to t:
//   s < T: w0 s + (w - w0) s^2 / (2 T);   s >= T: w0 T / 2 + w (s - T / 2).
// From rest at t = 0 (the default) that is w t^2 / (2 T), then w (t - T / 2).
double rotation_angle(const MeshMotion& motion, double t);
// Omega(t) = angular_speed(t) * axis.
Vec3 angular_velocity(const MeshMotion& motion, double t);
// The axis point at t (it moves with the translation): c + v t (t <= 0: c).
Vec3 axis_point_at(const MeshMotion& motion, double t);
// The rigid map from body to world coordinates at t (see the header comment).
RigidTransform body_to_world(const MeshMotion& motion, double t);
// Velocity of the wall material at world point p at time t: Omega(t) x (p - c(t)) + v.
Vec3 wall_velocity(const MeshMotion& motion, double t, const Vec3& p_world);

// world[i] = transform.apply(body[i]); the spans must have the same size. No allocation.
void move_vertices(std::span<const Vec3> body, const RigidTransform& transform, std::span<Vec3> world);

}  // namespace grancal::mesh
