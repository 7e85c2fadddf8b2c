#include "grancal/mesh/transform.hpp"

#include <cmath>

#include "grancal/core/error.hpp"

namespace grancal::mesh {

Mat3 operator*(const Mat3& a, const Mat3& b) {
  Mat3 r;
  for (int i = 0; i < 3; ++i) r.rows[i] = transpose_times(b, a.rows[i]);  // row_i(a) * b
  return r;
}

Mat3 transpose(const Mat3& m) {
  Mat3 t;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) t.rows[i][j] = m.rows[j][i];
  return t;
}

Mat3 rotation_matrix(const Vec3& k, double angle) {
  const double c = std::cos(angle), s = std::sin(angle), C = 1.0 - c;
  Mat3 r;
  r.rows[0] = {c + k.x * k.x * C, k.x * k.y * C - k.z * s, k.x * k.z * C + k.y * s};
  r.rows[1] = {k.y * k.x * C + k.z * s, c + k.y * k.y * C, k.y * k.z * C - k.x * s};
  r.rows[2] = {k.z * k.x * C - k.y * s, k.z * k.y * C + k.x * s, c + k.z * k.z * C};
  return r;
}

RigidTransform compose(const RigidTransform& outer, const RigidTransform& inner) {
  return {outer.rotation * inner.rotation, outer.rotation * inner.translation + outer.translation};
}

void validate(const LoadTransform& t) {
  if (!std::isfinite(t.scale) || !(t.scale > 0.0)) throw ParameterError("mesh scale", t.scale, "a finite value > 0");
  if (!isfinite(t.translation)) throw ParameterError("mesh translation", "components must be finite");
  if (!isfinite(t.rotation_axis)) throw ParameterError("mesh rotation axis", "components must be finite");
  if (!std::isfinite(t.rotation_angle)) throw ParameterError("mesh rotation angle", t.rotation_angle, "a finite angle");
  if (t.rotation_angle != 0.0 && !(norm(t.rotation_axis) > 0.0))
    throw ParameterError("mesh rotation axis", "must be non-zero when the rotation angle is non-zero");
}

namespace {
RigidTransform rotation_part(const LoadTransform& t) {
  RigidTransform r;
  if (t.rotation_angle != 0.0) r.rotation = rotation_matrix(normalized(t.rotation_axis), t.rotation_angle);
  return r;
}
}  // namespace

void apply_in_place(const LoadTransform& t, std::span<Vec3> points) {
  validate(t);
  const RigidTransform rot = rotation_part(t);
  for (Vec3& p : points) p = rot.apply(p * t.scale + t.translation);
}

void apply_in_place(const LoadTransform& t, std::span<std::array<Vec3, 3>> triangles) {
  validate(t);
  const RigidTransform rot = rotation_part(t);
  for (std::array<Vec3, 3>& tri : triangles)
    for (Vec3& p : tri) p = rot.apply(p * t.scale + t.translation);
}

Vec3 apply(const LoadTransform& t, const Vec3& p) {
  Vec3 q = p;
  apply_in_place(t, std::span<Vec3>(&q, 1));
  return q;
}

}  // namespace grancal::mesh
