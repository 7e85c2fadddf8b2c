#include "grancal/mesh/transform.hpp"

#include <gtest/gtest.h>

#include <limits>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "unit/mesh/mesh_test_util.hpp"

namespace grancal::mesh {
namespace {

using testing::expect_near;

TEST(Transform, RotationMatrixMatchesRodriguesFormula) {
  const Vec3 k = normalized(Vec3{1.0, -2.0, 0.5});
  const Vec3 v{0.3, 0.7, -1.1};
  for (double angle : {0.0, 0.4, 2.0, -3.0}) expect_near(rotation_matrix(k, angle) * v, rotate(v, k, angle), 1e-15);
}

TEST(Transform, RigidInverseUndoesApply) {
  RigidTransform t{rotation_matrix(normalized(Vec3{0.2, 1.0, 0.3}), 1.3), {0.5, -1.0, 2.0}};
  const Vec3 p{1.0, 2.0, 3.0};
  expect_near(t.apply_inverse(t.apply(p)), p, 1e-14);
  expect_near(t.apply_inverse_to_direction(t.apply_to_direction(p)), p, 1e-14);
  const RigidTransform u{rotation_matrix(Vec3{0, 0, 1}, -0.7), {1.0, 0.0, 0.0}};
  expect_near(compose(t, u).apply(p), t.apply(u.apply(p)), 1e-14);
}

TEST(Transform, LoadTransformOrderIsScaleThenTranslateThenRotate) {
  LoadTransform t;
  t.scale = 3.0;
  t.translation = {1.0, 2.0, 0.0};
  t.rotation_axis = {0.0, 0.0, 2.0};  // normalised internally
  t.rotation_angle = 0.5 * pi;
  // p' = Rz(90 deg) (3 p + (1,2,0)); Rz(90 deg)(x, y, z) = (-y, x, z).
  // p = (1, 0, 0): 3p + t = (4, 2, 0) -> (-2, 4, 0).
  expect_near(apply(t, Vec3{1.0, 0.0, 0.0}), Vec3{-2.0, 4.0, 0.0}, 1e-14);
  // Another order would differ: rotate first then scale+translate gives (1, 5, 0).
  const Vec3 other = Vec3{0.0, 1.0, 0.0} * 3.0 + t.translation;
  EXPECT_GT(norm(apply(t, Vec3{1.0, 0.0, 0.0}) - other), 1.0);
  // p = (0, 0, 1): 3p + t = (1, 2, 3) -> (-2, 1, 3).
  expect_near(apply(t, Vec3{0.0, 0.0, 1.0}), Vec3{-2.0, 1.0, 3.0}, 1e-14);
}

TEST(Transform, IdentityByDefault) {
  const Vec3 p{0.1, -0.2, 0.3};
  EXPECT_EQ(apply(LoadTransform{}, p), p);
}

TEST(Transform, NonFiniteOrInvalidTransformIsAnError) {
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  LoadTransform t;
  t.scale = nan;
  EXPECT_THROW(validate(t), ParameterError);
  t = {};
  t.scale = 0.0;
  EXPECT_THROW(validate(t), ParameterError);
  t = {};
  t.translation = {0.0, inf, 0.0};
  EXPECT_THROW(validate(t), ParameterError);
  t = {};
  t.rotation_angle = inf;
  EXPECT_THROW(validate(t), ParameterError);
  t = {};
  t.rotation_axis = {nan, 0.0, 1.0};
  EXPECT_THROW(validate(t), ParameterError);
  t = {};
  t.rotation_axis = {0.0, 0.0, 0.0};
  t.rotation_angle = 1.0;
  EXPECT_THROW(validate(t), ParameterError);
  t.rotation_angle = 0.0;
  EXPECT_NO_THROW(validate(t));
}

}  // namespace
}  // namespace grancal::mesh
