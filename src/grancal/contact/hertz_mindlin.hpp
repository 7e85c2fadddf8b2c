#pragma once
// The contact law of PHYSICS.md as small inline sub-models, composed at compile time:
// Hertz normal force with viscoelastic damping, Mindlin tangential spring with history and
// Coulomb cap, and a rolling-resistance model (none, CDT or EPSD2) chosen by template
// parameter so that the contact loop carries no branches for unused models.
#include <algorithm>
#include <cmath>

#include "grancal/core/vec3.hpp"
#include "grancal/model/contact_law.hpp"
#include "grancal/model/pair_table.hpp"
#include "grancal/contact/history.hpp"

namespace grancal::contact {

// What the law needs to know about one touching pair (i and j; j may be a wall).
struct Kinematics {
  Vec3 en;          // unit normal, from j to i
  double delta;     // overlap R_i + R_j - d > 0
  double r_star;    // 1/R* = 1/R_i + 1/R_j   (wall: R_i)
  double m_star;    // 1/m* = 1/m_i + 1/m_j   (wall: m_i)
  double c_i, c_j;  // contact radii R - delta/2 (wall: c_j = 0)
  Vec3 vr;          // v_i - v_j (wall: v_j = wall velocity at the contact point)
  Vec3 w_lever;     // c_i w_i + c_j w_j
  Vec3 wr;          // w_i - w_j, before its torsion part is removed (wall: w_i, or w_i - Omega)
};

struct Result {
  Vec3 force_i;   // on i; j gets -force_i
  Vec3 torque_i;
  Vec3 torque_j;
  double fn;      // signed normal force
};

// Hertz normal force (PHYSICS.md "Normal force"):
//   k_n = (4/3) Y* sqrt(R* delta),  gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*),  F_n = k_n delta - gamma_n vn
struct HertzNormal {
  double k_n, gamma_n, fn;
};

template <bool LimitForce>
inline HertzNormal hertz_normal(const PairConstants& c, const Kinematics& k, double sqrt_rd, double sqrt_m_sqrt_rd) {
  HertzNormal n;
  n.k_n = (4.0 / 3.0) * c.y_star * sqrt_rd;
  n.gamma_n = c.damp_n * sqrt_m_sqrt_rd;
  n.fn = n.k_n * k.delta - n.gamma_n * dot(k.vr, k.en);
  if constexpr (LimitForce) n.fn = std::max(n.fn, 0.0);
  return n;
}

// Mindlin no-slip spring with history and Coulomb cap (PHYSICS.md "Tangential force"):
//   s += vtr dt; s -= (s.en) en; Ft = -k_t s; if |Ft| > mu|F_n|: Ft scaled to mu|F_n|, s = -Ft/k_t;
//   else Ft -= gamma_t vtr.
inline Vec3 mindlin_tangential(const PairConstants& c, const Kinematics& k, double fn, double k_t, double sqrt_m_sqrt_rd,
                               double dt, Vec3& shear) {
  const Vec3 vt = k.vr - k.en * dot(k.vr, k.en);
  const Vec3 vtr = vt - cross(k.w_lever, k.en);
  Vec3 s = shear + vtr * dt;
  s -= k.en * dot(s, k.en);
  Vec3 ft = s * (-k_t);
  const double ft2 = norm2(ft);
  const double cap = c.mu * std::abs(fn);
  if (ft2 > cap * cap) {
    ft *= cap / std::sqrt(ft2);
    s = ft * (-1.0 / k_t);
  } else {
    ft -= vtr * (c.damp_t * sqrt_m_sqrt_rd);  // gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*)
  }
  shear = s;
  return ft;
}

// Rolling resistance (PHYSICS.md "Rolling resistance"). Returns the torque on i (j gets -).
template <RollingModel R>
inline Vec3 rolling_torque(const PairConstants& c, const Kinematics& k, double fn, double k_n, double k_t, double dt,
                           Vec3& roll) {
  if constexpr (R == RollingModel::epsd2) {
    // k_r = k_t R*^2; M += k_r wr dt; |M| <= mu_r R* |F_n|; torque on i -M.
    const Vec3 wr = k.wr - k.en * dot(k.wr, k.en);
    Vec3 m = roll + wr * (k_t * k.r_star * k.r_star * dt);
    const double m_max = c.mu_r * k.r_star * std::abs(fn);
    const double m2 = norm2(m);
    if (m2 > m_max * m_max) m *= m_max / std::sqrt(m2);
    roll = m;
    return -m;
  } else if constexpr (R == RollingModel::cdt) {
    // torque on i: -mu_r R* (k_n delta) (w - (w.en) en) / |w|, normalised by the full |w|.
    (void)dt; (void)k_t; (void)roll;
    const double wmag = norm(k.wr);
    if (!(wmag > 0.0)) return {};
    const Vec3 w_perp = k.wr - k.en * dot(k.wr, k.en);
    return w_perp * (-c.mu_r * k.r_star * k_n * k.delta / wmag);
  } else {
    (void)c; (void)k; (void)fn; (void)k_n; (void)k_t; (void)dt; (void)roll;
    return {};
  }
}

// The whole law for one touching pair; updates the pair's history in place.
template <RollingModel R, bool LimitForce>
inline Result hertz_mindlin(const PairConstants& c, const Kinematics& k, double dt, PairHistory& h) {
  const double sqrt_rd = std::sqrt(k.r_star * k.delta);          // sqrt(R* delta)
  const double sqrt_m_sqrt_rd = std::sqrt(k.m_star * sqrt_rd);   // sqrt(m* sqrt(R* delta)), for gamma_n, gamma_t
  const HertzNormal n = hertz_normal<LimitForce>(c, k, sqrt_rd, sqrt_m_sqrt_rd);
  const double k_t = 8.0 * c.g_star * sqrt_rd;                   // k_t = S_t = 8 G* sqrt(R* delta)
  const Vec3 ft = mindlin_tangential(c, k, n.fn, k_t, sqrt_m_sqrt_rd, dt, h.shear);
  Result r;
  r.fn = n.fn;
  r.force_i = k.en * n.fn + ft;
  const Vec3 en_x_ft = cross(k.en, ft);
  r.torque_i = en_x_ft * (-k.c_i);  // -c_i (en x Ft)
  r.torque_j = en_x_ft * (-k.c_j);  // -c_j (en x Ft)
  const Vec3 tr = rolling_torque<R>(c, k, n.fn, n.k_n, k_t, dt, h.roll);
  r.torque_i += tr;
  r.torque_j -= tr;
  return r;
}

}  // namespace grancal::contact
