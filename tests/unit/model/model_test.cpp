// Parameter validation of materials, pairs and the compiled scene: every error names the
// offending parameter (ParameterError).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "error_text.hpp"
#include "grancal/core/error.hpp"
#include "grancal/model/model.hpp"

using namespace grancal;
using grancal::testing::mentions;
using grancal::testing::thrown_message;

namespace {

constexpr double not_a_number = std::numeric_limits<double>::quiet_NaN();
constexpr double infinite = std::numeric_limits<double>::infinity();

SceneSpec valid_scene() {
  SceneSpec s;
  s.materials = {{"sugar", 1570.0, 4.5e8, 0.252, false}, {"steel", 0.0, 2e11, 0.3, true}};
  s.pairs = {{0, 0, {0.16, 0.5, 0.1}}, {0, 1, {0.3, 0.4, 0.05}}};
  s.dt = 1e-6;
  s.planes.push_back(PlaneWall{{0.0, 0.0, 0.0}, {0.0, 0.0, 2.0}, 1, {}});
  return s;
}

std::string compile_error(const SceneSpec& s) {
  return thrown_message<ParameterError>([&] { compile_model(s); });
}

}  // namespace

TEST(Model, ValidSceneCompiles) {
  const Model m = compile_model(valid_scene());
  EXPECT_EQ(m.type_count(), 2);
  EXPECT_TRUE(m.has_pair(0, 1));
  EXPECT_TRUE(m.has_pair(1, 0));
  EXPECT_FALSE(m.has_pair(1, 1));
  EXPECT_DOUBLE_EQ(m.planes[0].normal.z, 1.0) << "normals are normalised";
  EXPECT_EQ(m.wall_slots(), 1);
  EXPECT_DOUBLE_EQ(m.pairs(0, 1).mu, 0.4);
}

TEST(Model, YoungsModulusMustBePositiveAndFinite) {
  for (double y : {-1.0, 0.0, not_a_number, infinite}) {
    SceneSpec s = valid_scene();
    s.materials[0].youngs_modulus = y;
    const std::string msg = compile_error(s);
    EXPECT_TRUE(mentions(msg, "youngs_modulus")) << msg;
    EXPECT_TRUE(mentions(msg, "sugar")) << msg;
  }
  SceneSpec s = valid_scene();
  s.materials[1].youngs_modulus = -2e11;  // walls too
  EXPECT_TRUE(mentions(compile_error(s), "steel"));
}

TEST(Model, DensityMustBePositiveForParticlesOnly) {
  for (double rho : {-1570.0, 0.0, not_a_number}) {
    SceneSpec s = valid_scene();
    s.materials[0].density = rho;
    EXPECT_TRUE(mentions(compile_error(s), "density"));
  }
  SceneSpec s = valid_scene();
  s.materials[1].density = 0.0;  // a wall needs none
  EXPECT_NO_THROW(compile_model(s));
}

TEST(Model, PoissonRatioInRange) {
  for (double nu : {0.5, -1.0, 0.7, not_a_number}) {
    SceneSpec s = valid_scene();
    s.materials[0].poisson_ratio = nu;
    EXPECT_TRUE(mentions(compile_error(s), "poisson_ratio")) << nu;
  }
}

// e in (0, 1]: 0 would give ln(0) and beta = -1; > 1 creates energy.
TEST(Model, RestitutionInHalfOpenUnitInterval) {
  for (double e : {0.0, -0.5, 1.0001, not_a_number, infinite}) {
    SceneSpec s = valid_scene();
    s.pairs[1].coefficients.restitution = e;
    const std::string msg = compile_error(s);
    EXPECT_TRUE(mentions(msg, "restitution")) << msg;
    EXPECT_TRUE(mentions(msg, "sugar-steel")) << msg;
  }
  SceneSpec s = valid_scene();
  s.pairs[0].coefficients.restitution = 1.0;
  EXPECT_NO_THROW(compile_model(s));
}

TEST(Model, FrictionMustBeNonNegative) {
  SceneSpec s = valid_scene();
  s.pairs[0].coefficients.mu = -0.1;
  EXPECT_TRUE(mentions(compile_error(s), "mu"));
  s = valid_scene();
  s.pairs[0].coefficients.mu_r = -0.1;
  EXPECT_TRUE(mentions(compile_error(s), "mu_r"));
  s = valid_scene();
  s.pairs[0].coefficients.mu = not_a_number;
  EXPECT_TRUE(mentions(compile_error(s), "mu"));
  s = valid_scene();
  s.pairs[0].coefficients.mu = 0.0;
  s.pairs[0].coefficients.mu_r = 0.0;
  EXPECT_NO_THROW(compile_model(s));
}

TEST(Model, MissingPairsAreNamed) {
  SceneSpec s = valid_scene();
  s.pairs.pop_back();  // sugar-steel, needed by the plane
  const std::string msg = compile_error(s);
  EXPECT_TRUE(mentions(msg, "sugar-steel")) << msg;
  EXPECT_TRUE(mentions(msg, "plane wall 0")) << msg;
  s = valid_scene();
  s.materials.push_back({"salt", 2160.0, 3e10, 0.25, false});
  s.pairs.push_back({2, 1, {0.5, 0.5, 0.1}});
  EXPECT_TRUE(mentions(compile_error(s), "sugar-salt"));
}

TEST(Model, WallAndSceneParameters) {
  SceneSpec s = valid_scene();
  s.planes[0].normal = {};
  EXPECT_TRUE(mentions(compile_error(s), "plane wall 0 normal"));
  s = valid_scene();
  s.cylinders.push_back(CylinderWall{{}, {0.0, 1.0, 0.0}, -0.1, 0.1, true, 1, {}});
  EXPECT_TRUE(mentions(compile_error(s), "cylinder wall 0 radius"));
  s = valid_scene();
  s.cylinders.push_back(CylinderWall{{}, {0.0, 1.0, 0.0}, 0.1, 0.1, true, 1, {not_a_number, 0.0}});
  EXPECT_TRUE(mentions(compile_error(s), "omega"));
  s = valid_scene();
  s.dt = -1e-6;
  EXPECT_TRUE(mentions(compile_error(s), "dt"));
  s = valid_scene();
  s.gravity = {0.0, 0.0, not_a_number};
  EXPECT_TRUE(mentions(compile_error(s), "gravity"));
  s = valid_scene();
  s.pairs.push_back({5, 0, {0.5, 0.5, 0.1}});
  EXPECT_TRUE(mentions(compile_error(s), "type index 5"));
  s = valid_scene();
  s.materials.push_back({"glass", 0.0, 6e10, 0.2, true});
  s.pairs.push_back({1, 2, {0.5, 0.5, 0.1}});
  EXPECT_TRUE(mentions(compile_error(s), "two walls"));
}

TEST(Model, CylinderHasThreeHistorySlots) {
  SceneSpec s = valid_scene();
  s.cylinders.push_back(CylinderWall{{}, {0.0, 3.0, 0.0}, 0.1, 0.05, true, 1, {2.0, 1.0}});
  const Model m = compile_model(s);
  EXPECT_EQ(m.wall_slots(), 1 + cylinder_slots);
  EXPECT_DOUBLE_EQ(m.cylinders[0].axis.y, 1.0);
  // omega(t) = omega min(1, t / ramp_time)
  EXPECT_DOUBLE_EQ(m.cylinders[0].spin.omega_at(0.25), 0.5);
  EXPECT_DOUBLE_EQ(m.cylinders[0].spin.omega_at(3.0), 2.0);
}

namespace grancal {
namespace {

TEST(Spin, ContinuedFromAStageRampsFromItsSpeed) {
  // omega(t) = omega_from + (omega - omega_from) min(1, (t - t0) / T) after t0 (model/walls.hpp)
  const Spin first{2.0, 0.5};
  EXPECT_EQ(first.omega_at(0.25), 1.0);
  EXPECT_EQ(first.omega_at(3.0), 2.0);
  const Spin next = continued(first, 3.0, 6.0, 0.5);
  EXPECT_EQ(next.omega_at(3.0), 2.0);
  EXPECT_EQ(next.omega_at(1.0), 2.0);   // before the step: the speed it stepped from
  EXPECT_DOUBLE_EQ(next.omega_at(3.125), 3.0);
  EXPECT_EQ(next.omega_at(3.5), 6.0);
  EXPECT_EQ(next.omega_at(9.0), 6.0);
  // a step during the earlier ramp starts from where that ramp had got to
  EXPECT_DOUBLE_EQ(continued(first, 0.25, 4.0, 1.0).omega_at(0.75), 1.0 + 3.0 * 0.5);
}

}  // namespace
}  // namespace grancal
