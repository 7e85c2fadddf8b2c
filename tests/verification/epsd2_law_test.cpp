// The EPSD2 rolling spring of the contact law (contact/hertz_mindlin.hpp), called directly on a
// hand-made contact (PHYSICS.md "Rolling resistance"):
//   k_r = k_t R*^2, k_t = 8 G* sqrt(R* delta);  M += k_r w_r dt;  |M| <= mu_r R* |F_n|;
//   torque on i -M, on j +M;  w_r has its normal (torsion) part removed.
#include <gtest/gtest.h>

#include <cmath>

#include "grancal/contact/hertz_mindlin.hpp"
#include "scenes.hpp"

using namespace grancal;
using namespace grancal::verification;

namespace {

contact::Kinematics resting_pair(double delta, const Vec3& wr) {
  contact::Kinematics k{};
  k.en = {0.0, 0.0, 1.0};
  k.delta = delta;
  k.r_star = 2.5e-3;  // two 5 mm spheres
  k.m_star = 0.5 * sphere_mass(2500.0, 5e-3);
  k.c_i = k.c_j = 5e-3 - 0.5 * delta;
  k.vr = {};
  k.w_lever = {};  // no rolling of the contact point: the tangential spring stays unloaded
  k.wr = wr;
  return k;
}

}  // namespace

TEST(Epsd2Law, SpringGrowsAtKrPerRotationThenCapsAtMuRRFn) {
  const PairConstants c = make_pair_constants(soft(), soft(), {0.5, 0.5, 0.1});
  const double delta = 1e-5, dt = 1e-5;
  const Vec3 wr{0.3, -0.4, 2.0};  // 2.0 about the normal: torsion, must be ignored
  const contact::Kinematics k = resting_pair(delta, wr);
  const double k_t = 8.0 * c.g_star * std::sqrt(k.r_star * delta);
  const double k_r = k_t * k.r_star * k.r_star;
  const double fn = (4.0 / 3.0) * c.y_star * std::sqrt(k.r_star * delta) * delta;  // vn = 0: no damping
  const double cap = c.mu_r * k.r_star * fn;
  const Vec3 wr_t{0.3, -0.4, 0.0};
  PairHistory h{};
  bool capped = false;
  for (int n = 1; n <= 400; ++n) {
    const contact::Result r = contact::hertz_mindlin<RollingModel::epsd2, false>(c, k, dt, h);
    ASSERT_NEAR(r.fn, fn, 1e-12 * fn);
    const Vec3 elastic = wr_t * (k_r * dt * n);  // M = k_r theta, theta = n dt w_r
    const Vec3 expected = norm(elastic) > cap ? elastic * (cap / norm(elastic)) : elastic;
    capped = capped || norm(elastic) > cap;
    ASSERT_LT(norm(r.torque_i + expected), 1e-12 * norm(expected)) << "step " << n;
    ASSERT_LT(norm(r.torque_j - expected), 1e-12 * norm(expected)) << "step " << n;
  }
  EXPECT_TRUE(capped) << "the test should reach the cap";
  EXPECT_NEAR(norm(h.roll), cap, 1e-12 * cap);
}

// Reversing the rotation unloads the spring elastically from the cap (no memory of the excess).
TEST(Epsd2Law, ReversalUnloadsFromTheCap) {
  const PairConstants c = make_pair_constants(soft(), soft(), {0.5, 0.5, 0.1});
  const double delta = 1e-5, dt = 1e-5;
  const contact::Kinematics fwd = resting_pair(delta, {0.0, 1.0, 0.0});
  const contact::Kinematics back = resting_pair(delta, {0.0, -1.0, 0.0});
  const double k_r = 8.0 * c.g_star * std::sqrt(fwd.r_star * delta) * fwd.r_star * fwd.r_star;
  PairHistory h{};
  for (int n = 0; n < 1000; ++n) contact::hertz_mindlin<RollingModel::epsd2, false>(c, fwd, dt, h);
  const double cap = norm(h.roll);
  const contact::Result r = contact::hertz_mindlin<RollingModel::epsd2, false>(c, back, dt, h);
  EXPECT_NEAR(r.torque_i.y, -(cap - k_r * dt), 1e-12 * cap);
}
