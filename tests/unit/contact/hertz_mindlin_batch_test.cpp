// The batched (SIMD) contact law against the scalar one (hertz_mindlin.hpp) on random
// touching pairs: sticking and sliding, rolling springs below and at their cap, every
// rolling model, with and without the force clamp. The two must agree to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "grancal/contact/hertz_mindlin.hpp"
#include "grancal/contact/hertz_mindlin_batch.hpp"
#include "grancal/core/constants.hpp"

using namespace grancal;
using namespace grancal::contact;

namespace {

struct Lane {
  Vec3 xi, xj, vi, vj, wi, wj;
  double ri, rj, mi, mj;
  PairConstants c;
  PairHistory h;
};

// Random touching pairs of the thesis's sugar scale: radii 0.4-0.7 mm, overlaps up to 1 %
// of R, speeds up to 0.5 m/s, spins up to 500 rad/s, histories from zero to well past the
// Coulomb and rolling caps (so that both branches of each cap are taken).
std::vector<Lane> random_lanes(int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  const Material sugar{"sugar", 1570.0, 4.5e8, 0.252, false};
  const Material steel{"steel", 7800.0, 2e9, 0.3, false};
  auto vec = [&](double s) { return Vec3{u(rng) * s, u(rng) * s, u(rng) * s}; };
  std::vector<Lane> lanes;
  for (int a = 0; a < n; ++a) {
    Lane l;
    l.ri = 4e-4 + 3e-4 * pos(rng);
    l.rj = 4e-4 + 3e-4 * pos(rng);
    l.mi = 1570.0 * 4.0 / 3.0 * pi * l.ri * l.ri * l.ri;
    l.mj = 1570.0 * 4.0 / 3.0 * pi * l.rj * l.rj * l.rj;
    const Vec3 dir = normalized(vec(1.0) + Vec3{1e-3, 0.0, 0.0});
    const double delta = 1e-2 * std::min(l.ri, l.rj) * pos(rng) + 1e-9;
    l.xj = vec(0.02);
    l.xi = l.xj + dir * (l.ri + l.rj - delta);
    l.vi = vec(0.5);
    l.vj = vec(0.5);
    l.wi = vec(500.0);
    l.wj = vec(500.0);
    l.c = make_pair_constants(sugar, a % 3 == 0 ? steel : sugar, {0.16, 0.1 + 0.8 * pos(rng), 0.05 + pos(rng)});
    const double k_t = 8.0 * l.c.g_star * std::sqrt(l.ri * l.rj / (l.ri + l.rj) * delta);
    const double fn_scale = 4.0 / 3.0 * l.c.y_star * std::sqrt(l.ri * delta) * delta;
    // springs from zero to about 3x their caps
    l.h.shear = vec(3.0 * fn_scale / k_t * pos(rng));
    l.h.roll = vec(3.0 * fn_scale * l.ri * pos(rng));
    if (a % 7 == 0) l.h = {};  // a contact that just started
    lanes.push_back(l);
  }
  return lanes;
}

// Lane a of the batch against the scalar law's result and history: round-off, relative to
// the size of each quantity, 1e-12 (double precision, a few dozen operations, fused
// multiply-adds taken differently).
template <RollingModel R>
void expect_lane_equals(const PairBatch& b, int a, const Result& r, const PairHistory& h) {
  auto expect_vec = [&](const Vec3& got, const Vec3& want, const char* what) {
    EXPECT_LT(norm(got - want) / (norm(want) + 1e-300), 1e-12) << what << " lane " << a;
  };
  expect_vec({b.fx[a], b.fy[a], b.fz[a]}, r.force_i, "force");
  expect_vec({b.tix[a], b.tiy[a], b.tiz[a]}, r.torque_i, "torque_i");
  expect_vec({b.tjx[a], b.tjy[a], b.tjz[a]}, r.torque_j, "torque_j");
  expect_vec({b.sx[a], b.sy[a], b.sz[a]}, h.shear, "shear history");
  if constexpr (R == RollingModel::epsd2) expect_vec({b.rx[a], b.ry[a], b.rz[a]}, h.roll, "rolling history");
}

template <RollingModel R, bool Limit>
void expect_batch_equals_scalar(unsigned seed) {
  constexpr double dt = 1e-6;
  const std::vector<Lane> lanes = random_lanes(batch_capacity, seed);
  PairBatch b;
  for (int a = 0; a < batch_capacity; ++a) {
    const Lane& l = lanes[a];
    const Vec3 d = l.xi - l.xj, vr = l.vi - l.vj;
    b.dx[a] = d.x; b.dy[a] = d.y; b.dz[a] = d.z;
    b.vx[a] = vr.x; b.vy[a] = vr.y; b.vz[a] = vr.z;
    b.wix[a] = l.wi.x; b.wiy[a] = l.wi.y; b.wiz[a] = l.wi.z;
    b.wjx[a] = l.wj.x; b.wjy[a] = l.wj.y; b.wjz[a] = l.wj.z;
    b.ri[a] = l.ri; b.rj[a] = l.rj; b.mi[a] = l.mi; b.mj[a] = l.mj;
    b.y_star[a] = l.c.y_star; b.g_star[a] = l.c.g_star; b.damp_n[a] = l.c.damp_n;
    b.damp_t[a] = l.c.damp_t; b.mu[a] = l.c.mu; b.mu_r[a] = l.c.mu_r;
    b.sx[a] = l.h.shear.x; b.sy[a] = l.h.shear.y; b.sz[a] = l.h.shear.z;
    b.rx[a] = l.h.roll.x; b.ry[a] = l.h.roll.y; b.rz[a] = l.h.roll.z;
  }
  hertz_mindlin_batch<R, Limit>(b, batch_capacity, dt);

  int sliding = 0, rolling_capped = 0;
  for (int a = 0; a < batch_capacity; ++a) {
    const Lane& l = lanes[a];
    // the scalar law, with the kinematics as sim/forces.cpp formed them for it
    const Vec3 dx = l.xi - l.xj;
    const double d = norm(dx);
    Kinematics k;
    k.en = dx * (1.0 / d);
    k.delta = l.ri + l.rj - d;
    k.r_star = l.ri * l.rj / (l.ri + l.rj);
    k.m_star = l.mi * l.mj / (l.mi + l.mj);
    k.c_i = l.ri - 0.5 * k.delta;
    k.c_j = l.rj - 0.5 * k.delta;
    k.vr = l.vi - l.vj;
    k.w_lever = l.wi * k.c_i + l.wj * k.c_j;
    k.wr = l.wi - l.wj;
    PairHistory h = l.h;
    const Result r = hertz_mindlin<R, Limit>(l.c, k, dt, h);

    // which branch the scalar law took: sliding puts |Ft| on the cap
    const double ft_cap = l.c.mu * std::abs(r.fn);
    const Vec3 ft = r.force_i - k.en * r.fn;
    if (std::abs(norm(ft) - ft_cap) < 1e-9 * (ft_cap + 1e-30)) ++sliding;
    if constexpr (R == RollingModel::epsd2)
      if (std::abs(norm(h.roll) - l.c.mu_r * k.r_star * std::abs(r.fn)) < 1e-9 * norm(h.roll)) ++rolling_capped;

    expect_lane_equals<R>(b, a, r, h);
  }
  // the random pairs must exercise both branches of the Coulomb cap (and of the rolling cap)
  EXPECT_GT(sliding, 4);
  EXPECT_LT(sliding, batch_capacity - 4);
  if constexpr (R == RollingModel::epsd2) {
    EXPECT_GT(rolling_capped, 4);
    EXPECT_LT(rolling_capped, batch_capacity - 4);
  }
}

// Particle-wall contacts (Wall = true): the same random lanes, with j taken as a wall
// moving at v_j and turning at w_j (R* = R_i, m* = m_i, c_j = 0), the normal and overlap
// given as the wall's geometry gives them, and the rolling spin relative to the wall or not.
template <RollingModel R, bool Limit>
void expect_wall_batch_equals_scalar(unsigned seed, bool rolling_relative) {
  constexpr double dt = 1e-6;
  const std::vector<Lane> lanes = random_lanes(batch_capacity, seed);
  PairBatch b;
  std::vector<Kinematics> ks;
  for (int a = 0; a < batch_capacity; ++a) {
    const Lane& l = lanes[a];
    const Vec3 dx = l.xi - l.xj;
    Kinematics k;
    k.en = dx * (1.0 / norm(dx));
    k.delta = 1e-2 * l.ri * (0.05 + 0.95 * std::abs(std::sin(a + 1.0)));
    k.r_star = l.ri;
    k.m_star = l.mi;
    k.c_i = l.ri - 0.5 * k.delta;
    k.c_j = 0.0;
    k.vr = l.vi - l.vj;
    k.w_lever = l.wi * k.c_i;
    k.wr = rolling_relative ? l.wi - l.wj : l.wi;
    ks.push_back(k);
    const Vec3 wj = rolling_relative ? l.wj : Vec3{};
    b.dx[a] = k.en.x; b.dy[a] = k.en.y; b.dz[a] = k.en.z;
    b.delta[a] = k.delta;
    b.vx[a] = k.vr.x; b.vy[a] = k.vr.y; b.vz[a] = k.vr.z;
    b.wix[a] = l.wi.x; b.wiy[a] = l.wi.y; b.wiz[a] = l.wi.z;
    b.wjx[a] = wj.x; b.wjy[a] = wj.y; b.wjz[a] = wj.z;
    b.ri[a] = l.ri; b.mi[a] = l.mi;
    b.rj[a] = 0.0; b.mj[a] = 0.0;  // not read by the wall law
    b.y_star[a] = l.c.y_star; b.g_star[a] = l.c.g_star; b.damp_n[a] = l.c.damp_n;
    b.damp_t[a] = l.c.damp_t; b.mu[a] = l.c.mu; b.mu_r[a] = l.c.mu_r;
    b.sx[a] = l.h.shear.x; b.sy[a] = l.h.shear.y; b.sz[a] = l.h.shear.z;
    b.rx[a] = l.h.roll.x; b.ry[a] = l.h.roll.y; b.rz[a] = l.h.roll.z;
  }
  hertz_mindlin_batch<R, Limit, true>(b, batch_capacity, dt);
  int sliding = 0;
  for (int a = 0; a < batch_capacity; ++a) {
    const Lane& l = lanes[a];
    PairHistory h = l.h;
    const Result r = hertz_mindlin<R, Limit>(l.c, ks[a], dt, h);
    const Vec3 ft = r.force_i - ks[a].en * r.fn;
    const double ft_cap = l.c.mu * std::abs(r.fn);
    if (std::abs(norm(ft) - ft_cap) < 1e-9 * (ft_cap + 1e-30)) ++sliding;
    expect_lane_equals<R>(b, a, r, h);  // torque_j: the rolling couple's reaction on the wall
  }
  EXPECT_GT(sliding, 4);
  EXPECT_LT(sliding, batch_capacity - 4);
}

}  // namespace

TEST(HertzMindlinBatch, WallContactsEqualScalarLaw) {
  expect_wall_batch_equals_scalar<RollingModel::epsd2, false>(11u, false);
  expect_wall_batch_equals_scalar<RollingModel::epsd2, false>(12u, true);
  expect_wall_batch_equals_scalar<RollingModel::epsd2, true>(13u, false);
  expect_wall_batch_equals_scalar<RollingModel::cdt, false>(14u, true);
  expect_wall_batch_equals_scalar<RollingModel::none, false>(15u, false);
}

TEST(HertzMindlinBatch, Epsd2EqualsScalarLaw) {
  for (unsigned seed : {1u, 2u, 3u}) expect_batch_equals_scalar<RollingModel::epsd2, false>(seed);
}
TEST(HertzMindlinBatch, Epsd2WithForceClampEqualsScalarLaw) { expect_batch_equals_scalar<RollingModel::epsd2, true>(4u); }
TEST(HertzMindlinBatch, CdtEqualsScalarLaw) {
  for (unsigned seed : {5u, 6u}) expect_batch_equals_scalar<RollingModel::cdt, false>(seed);
}
TEST(HertzMindlinBatch, NoRollingEqualsScalarLaw) { expect_batch_equals_scalar<RollingModel::none, false>(7u); }
