// The contact law on hand-made contacts (PHYSICS.md "Normal force", "Tangential force",
// "Rolling resistance"), checked against the formulas evaluated here independently.
#include <gtest/gtest.h>

#include <cmath>

#include "grancal/contact/hertz_mindlin.hpp"
#include "grancal/core/constants.hpp"

using namespace grancal;
using namespace grancal::contact;

namespace {

const Material glass{"glass", 2500.0, 1e7, 0.25, false};
constexpr double radius = 5e-3;

double mass() { return 2500.0 * 4.0 / 3.0 * pi * radius * radius * radius; }

// Two equal spheres along z, overlap delta, relative velocity vr, no spin.
Kinematics pair(double delta, const Vec3& vr) {
  Kinematics k{};
  k.en = {0.0, 0.0, 1.0};
  k.delta = delta;
  k.r_star = 0.5 * radius;
  k.m_star = 0.5 * mass();
  k.c_i = k.c_j = radius - 0.5 * delta;
  k.vr = vr;
  return k;
}

PairConstants constants(double e, double mu, double mu_r) { return make_pair_constants(glass, glass, {e, mu, mu_r}); }

// k_n = (4/3) Y* sqrt(R* delta); gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*), S_n = 2 Y* sqrt(R* delta)
double normal_force(const PairConstants& c, const Kinematics& k) {
  const double k_n = 4.0 / 3.0 * c.y_star * std::sqrt(k.r_star * k.delta);
  const double s_n = 2.0 * c.y_star * std::sqrt(k.r_star * k.delta);
  const double gamma_n = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(s_n * k.m_star);
  return k_n * k.delta - gamma_n * dot(k.vr, k.en);
}

}  // namespace

TEST(HertzMindlin, NormalForceElasticPlusDamping) {
  const PairConstants c = constants(0.5, 0.5, 0.0);
  for (double vn : {-0.3, 0.0, 0.2}) {
    const Kinematics k = pair(1e-5, {0.0, 0.0, vn});
    PairHistory h{};
    const Result r = hertz_mindlin<RollingModel::none, false>(c, k, 1e-6, h);
    const double fn = normal_force(c, k);
    EXPECT_NEAR(r.fn, fn, 1e-12 * std::abs(fn)) << "vn = " << vn;
    EXPECT_NEAR(r.force_i.z, fn, 1e-12 * std::abs(fn));
    EXPECT_EQ(r.force_i.x, 0.0);
  }
  // approaching (vn < 0) pushes harder than the elastic part
  PairHistory h{};
  EXPECT_GT((hertz_mindlin<RollingModel::none, false>(c, pair(1e-5, {0.0, 0.0, -0.3}), 1e-6, h).fn),
            4.0 / 3.0 * c.y_star * std::sqrt(0.5 * radius * 1e-5) * 1e-5);
}

// limitForce: without the clamp a fast separation gives F_n < 0 (LIGGGHTS default); with it F_n = 0.
TEST(HertzMindlin, LimitForceClampsAttraction) {
  const PairConstants c = constants(0.16, 0.5, 0.0);
  const Kinematics k = pair(1e-7, {0.0, 0.0, 1.0});
  PairHistory h1{}, h2{};
  EXPECT_LT((hertz_mindlin<RollingModel::none, false>(c, k, 1e-6, h1).fn), 0.0);
  EXPECT_EQ((hertz_mindlin<RollingModel::none, true>(c, k, 1e-6, h2).fn), 0.0);
}

// Below the cap: s = vtr dt (projected on the tangent plane), Ft = -k_t s - gamma_t vtr,
// k_t = 8 G* sqrt(R* delta), gamma_t = -2 sqrt(5/6) beta sqrt(k_t m*); torques -c (en x Ft).
TEST(HertzMindlin, TangentialSpringAndDampingBelowCap) {
  const PairConstants c = constants(0.5, 10.0, 0.0);
  const Kinematics k = pair(1e-5, {1e-3, 0.0, 0.0});
  PairHistory h{};
  h.shear = {0.0, 2e-9, 5e-9};  // a normal component is projected away
  const double dt = 1e-6;
  const Result r = hertz_mindlin<RollingModel::none, false>(c, k, dt, h);
  const double k_t = 8.0 * c.g_star * std::sqrt(k.r_star * k.delta);
  const double gamma_t = -2.0 * std::sqrt(5.0 / 6.0) * c.beta * std::sqrt(k_t * k.m_star);
  const Vec3 s{1e-3 * dt, 2e-9, 0.0};
  const Vec3 ft = s * (-k_t) - k.vr * gamma_t;
  EXPECT_LT(norm(h.shear - s), 1e-12 * norm(s));
  EXPECT_LT(norm(Vec3{r.force_i.x, r.force_i.y, 0.0} - ft), 1e-12 * norm(ft));
  const Vec3 torque = cross(k.en, ft) * (-k.c_i);
  EXPECT_LT(norm(r.torque_i - torque), 1e-12 * norm(torque));
  EXPECT_LT(norm(r.torque_j - torque), 1e-12 * norm(torque)) << "equal spheres: same torque on both";
}

// Above the cap: |Ft| = mu |F_n|, and s = -Ft / k_t (no damping while sliding).
TEST(HertzMindlin, CoulombCapWhileSliding) {
  const PairConstants c = constants(0.5, 0.3, 0.0);
  const Kinematics k = pair(1e-5, {0.0, 0.5, 0.0});
  PairHistory h{};
  const double dt = 1e-4;
  const Result r = hertz_mindlin<RollingModel::none, false>(c, k, dt, h);
  const double k_t = 8.0 * c.g_star * std::sqrt(k.r_star * k.delta);
  const Vec3 ft{r.force_i.x, r.force_i.y, 0.0};
  EXPECT_NEAR(norm(ft), 0.3 * std::abs(r.fn), 1e-12 * r.fn);
  EXPECT_LT(ft.y, 0.0) << "opposes the sliding";
  EXPECT_LT(norm(h.shear + ft * (1.0 / k_t)), 1e-12 * norm(h.shear));
}

// The contact point's velocity includes the spins: vtr = vt - (c_i w_i + c_j w_j) x en. A pair
// rolling on each other without slip (w_lever x en = vt) loads no spring.
TEST(HertzMindlin, SpinEntersTangentialVelocity) {
  const PairConstants c = constants(0.5, 0.5, 0.0);
  Kinematics k = pair(1e-5, {0.1, 0.0, 0.0});
  k.w_lever = {0.0, 0.1, 0.0};  // (0, 0.1, 0) x (0, 0, 1) = (0.1, 0, 0)
  PairHistory h{};
  const Result r = hertz_mindlin<RollingModel::none, false>(c, k, 1e-6, h);
  EXPECT_EQ(h.shear, Vec3{});
  EXPECT_EQ(r.force_i.x, 0.0);
}

// CDT: torque on i = -mu_r R* (k_n delta) (w - (w.en) en) / |w|, normalised by the full |w|.
TEST(HertzMindlin, CdtRollingTorque) {
  const PairConstants c = constants(0.5, 0.5, 0.2);
  Kinematics k = pair(1e-5, {0.0, 0.0, -0.1});  // damping must not enter the CDT torque
  k.wr = {3.0, 0.0, 4.0};
  PairHistory h{};
  const Result r = hertz_mindlin<RollingModel::cdt, false>(c, k, 1e-6, h);
  const double k_n_delta = 4.0 / 3.0 * c.y_star * std::sqrt(k.r_star * k.delta) * k.delta;
  const Vec3 expected = Vec3{3.0, 0.0, 0.0} * (-0.2 * k.r_star * k_n_delta / 5.0);
  EXPECT_LT(norm(r.torque_i - expected), 1e-12 * norm(expected));
  EXPECT_LT(norm(r.torque_j + expected), 1e-12 * norm(expected));
  k.wr = {};
  EXPECT_EQ((hertz_mindlin<RollingModel::cdt, false>(c, k, 1e-6, h).torque_i), Vec3{}) << "zero when w = 0";
}

TEST(HertzMindlin, NoRollingModelGivesNoRollingTorque) {
  const PairConstants c = constants(0.5, 0.5, 0.2);
  Kinematics k = pair(1e-5, {});
  k.wr = {1.0, 2.0, 0.0};
  PairHistory h{};
  const Result r = hertz_mindlin<RollingModel::none, false>(c, k, 1e-6, h);
  EXPECT_EQ(r.torque_i, Vec3{});
  EXPECT_EQ(h.roll, Vec3{});
}
