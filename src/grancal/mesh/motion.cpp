#include "grancal/mesh/motion.hpp"

#include <cmath>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"

namespace grancal::mesh {

namespace {
Vec3 unit_axis(const Vec3& axis) {
  if (!isfinite(axis) || !(norm(axis) > 0.0)) throw ParameterError("rotation axis", "must be finite and non-zero");
  return normalized(axis);
}

double elapsed(double t) { return t > 0.0 ? t : 0.0; }
}  // namespace

MeshMotion static_motion() { return {}; }

MeshMotion rotation_rpm(const Vec3& axis_point, const Vec3& axis, double rpm, double ramp_time) {
  if (!std::isfinite(rpm)) throw ParameterError("rotation speed (rpm)", rpm, "a finite value");
  MeshMotion m;
  m.axis_point = axis_point;
  m.axis = unit_axis(axis);
  m.omega = 2.0 * pi * rpm / 60.0;
  m.ramp_time = ramp_time;
  validate(m);
  return m;
}

MeshMotion rotation_period(const Vec3& axis_point, const Vec3& axis, double period, double ramp_time) {
  require_positive("rotation period", period);
  return rotation_rpm(axis_point, axis, 60.0 / period, ramp_time);
}

MeshMotion translation(const Vec3& velocity) {
  MeshMotion m;
  m.velocity = velocity;
  validate(m);
  return m;
}

void validate(const MeshMotion& m) {
  if (!isfinite(m.axis_point)) throw ParameterError("rotation axis point", "components must be finite");
  if (!isfinite(m.axis) || std::abs(norm(m.axis) - 1.0) > 1e-12)
    throw ParameterError("rotation axis", "must be a finite unit vector");
  if (!std::isfinite(m.omega)) throw ParameterError("angular speed", m.omega, "a finite value");
  require_non_negative("rotation ramp time", m.ramp_time);
  require_non_negative("rotation start time", m.start_time);
  if (!std::isfinite(m.omega_from) || !std::isfinite(m.start_angle))
    throw ParameterError("rotation start", "angular speed and angle must be finite");
  if (!isfinite(m.velocity)) throw ParameterError("translation velocity", "components must be finite");
}

MeshMotion continued(const MeshMotion& m, double t0, double omega, double ramp_time) {
  MeshMotion next = m;
  next.omega_from = angular_speed(m, t0);
  next.start_angle = rotation_angle(m, t0);
  next.start_time = t0;
  next.omega = omega;
  next.ramp_time = ramp_time;
  validate(next);
  return next;
}

// (From rest at t = 0, omega_from, start_time and start_angle are 0, and each expression
// below reduces to the plain ramp's with the same operations: the same bits.)
double angular_speed(const MeshMotion& m, double t) {
  const double s = elapsed(t - m.start_time);
  if (s < m.ramp_time) return m.omega_from + (m.omega - m.omega_from) * s / m.ramp_time;  // only when ramp_time > 0
  return m.omega;
}

double rotation_angle(const MeshMotion& m, double t) {
  const double s = elapsed(t - m.start_time);
  const double T = m.ramp_time;
  if (s < T) return m.start_angle + m.omega_from * s + 0.5 * (m.omega - m.omega_from) * s * s / T;
  return m.start_angle + 0.5 * m.omega_from * T + m.omega * (s - 0.5 * T);
}

Vec3 angular_velocity(const MeshMotion& m, double t) { return m.axis * angular_speed(m, t); }

Vec3 axis_point_at(const MeshMotion& m, double t) { return m.axis_point + m.velocity * elapsed(t); }

RigidTransform body_to_world(const MeshMotion& m, double t) {
  // x_w = R (x_b - c) + c + v t = R x_b + (c - R c + v t)
  RigidTransform r;
  r.rotation = rotation_matrix(m.axis, rotation_angle(m, t));
  r.translation = m.axis_point - r.rotation * m.axis_point + m.velocity * elapsed(t);
  return r;
}

Vec3 wall_velocity(const MeshMotion& m, double t, const Vec3& p_world) {
  return cross(angular_velocity(m, t), p_world - axis_point_at(m, t)) + m.velocity;
}

void move_vertices(std::span<const Vec3> body, const RigidTransform& transform, std::span<Vec3> world) {
  if (body.size() != world.size()) throw Error("move_vertices: body and world vertex counts differ");
  for (std::size_t i = 0; i < body.size(); ++i) world[i] = transform.apply(body[i]);
}

}  // namespace grancal::mesh
