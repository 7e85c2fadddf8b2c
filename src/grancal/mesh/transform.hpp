#pragma once
// Rigid transforms (rotation matrix + translation) and the similarity transform applied to a
// mesh when it is loaded (scale, then translate, then rotate).
#include <array>
#include <span>

#include "grancal/core/vec3.hpp"

namespace grancal::mesh {

// 3x3 matrix stored by rows; only what rigid motions need.
struct Mat3 {
  std::array<Vec3, 3> rows{Vec3{1.0, 0.0, 0.0}, Vec3{0.0, 1.0, 0.0}, Vec3{0.0, 0.0, 1.0}};
};

inline Vec3 operator*(const Mat3& m, const Vec3& v) { return {dot(m.rows[0], v), dot(m.rows[1], v), dot(m.rows[2], v)}; }
// m^T v without forming the transpose.
inline Vec3 transpose_times(const Mat3& m, const Vec3& v) { return m.rows[0] * v.x + m.rows[1] * v.y + m.rows[2] * v.z; }
Mat3 operator*(const Mat3& a, const Mat3& b);
Mat3 transpose(const Mat3& m);

// Rotation by angle [rad] about unit_axis, right-hand rule (Rodrigues):
//   R = cos(a) I + sin(a) [k]x + (1 - cos(a)) k k^T
Mat3 rotation_matrix(const Vec3& unit_axis, double angle);

// x' = rotation x + translation.
struct RigidTransform {
  Mat3 rotation;
  Vec3 translation;

  Vec3 apply(const Vec3& p) const { return rotation * p + translation; }
  Vec3 apply_to_direction(const Vec3& d) const { return rotation * d; }
  // The inverse map x = R^T (x' - t): world point -> body frame.
  Vec3 apply_inverse(const Vec3& p) const { return transpose_times(rotation, p - translation); }
  Vec3 apply_inverse_to_direction(const Vec3& d) const { return transpose_times(rotation, d); }
};

// (outer o inner)(x) = outer(inner(x)).
RigidTransform compose(const RigidTransform& outer, const RigidTransform& inner);

// The transform applied to a mesh on load, in this order:
//   1. scale about the origin, 2. translate, 3. rotate about rotation_axis through the origin,
// i.e. p' = R(axis, angle) (scale p + translation).
struct LoadTransform {
  double scale = 1.0;
  Vec3 translation{};
  Vec3 rotation_axis{0.0, 0.0, 1.0};  // need not be unit; must be non-zero when angle != 0
  double rotation_angle = 0.0;        // [rad], right-hand rule about rotation_axis
};

// Throws ParameterError for a non-finite value, scale <= 0, or a zero axis with a non-zero angle.
void validate(const LoadTransform& transform);
// Validates, then maps every point in place.
void apply_in_place(const LoadTransform& transform, std::span<Vec3> points);
void apply_in_place(const LoadTransform& transform, std::span<std::array<Vec3, 3>> triangles);
Vec3 apply(const LoadTransform& transform, const Vec3& p);

}  // namespace grancal::mesh
