#pragma once
// The contact law of hertz_mindlin.hpp over a batch of touching particle pairs held as
// structure of arrays, written as one loop without branches so that the compiler runs it
// in SIMD lanes (AVX2 / AVX-512): the caller gathers the pairs' kinematics into the batch,
// calls hertz_mindlin_batch and scatters the forces, torques and histories back.
//
// The formulas are those of the scalar law, term for term (PHYSICS.md "Normal force",
// "Tangential force", "Rolling resistance"); the two differ only by round-off (the order
// in which the compiler fuses multiply-adds). tests/unit/contact checks that on random pairs.
#include <algorithm>
#include <cmath>

#include "grancal/model/contact_law.hpp"

namespace grancal::contact {

// Particle-wall contacts (Wall = true) run through the same loop: the wall has infinite
// radius and mass (R* = R_i, m* = m_i, c_j = 0), and the batch holds the contact's unit
// normal in d and its overlap in delta, as the wall's geometry gives them; vr = v_i - the
// wall's velocity at the contact, w_j = the wall's angular velocity or zero (the rolling
// model's relative spin w_i - w_j; the lever c_j w_j vanishes).

// Lanes per batch; a multiple of every SIMD width the loop may run at.
inline constexpr int batch_capacity = 64;

struct PairBatch {
  // inputs: d = x_i - x_j, vr = v_i - v_j, w_i, w_j, radii, masses, pair constants
  alignas(64) double dx[batch_capacity], dy[batch_capacity], dz[batch_capacity];
  alignas(64) double vx[batch_capacity], vy[batch_capacity], vz[batch_capacity];
  alignas(64) double wix[batch_capacity], wiy[batch_capacity], wiz[batch_capacity];
  alignas(64) double wjx[batch_capacity], wjy[batch_capacity], wjz[batch_capacity];
  alignas(64) double ri[batch_capacity], rj[batch_capacity], mi[batch_capacity], mj[batch_capacity];
  alignas(64) double delta[batch_capacity];  // walls only: the overlap (d is then the unit normal)
  alignas(64) double y_star[batch_capacity], g_star[batch_capacity], damp_n[batch_capacity];
  alignas(64) double damp_t[batch_capacity], mu[batch_capacity], mu_r[batch_capacity];
  // history in (before the step) and out (after): tangential spring s, rolling spring M
  alignas(64) double sx[batch_capacity], sy[batch_capacity], sz[batch_capacity];
  alignas(64) double rx[batch_capacity], ry[batch_capacity], rz[batch_capacity];
  // outputs: force on i (j gets -F), torques on i and j
  alignas(64) double fx[batch_capacity], fy[batch_capacity], fz[batch_capacity];
  alignas(64) double tix[batch_capacity], tiy[batch_capacity], tiz[batch_capacity];
  alignas(64) double tjx[batch_capacity], tjy[batch_capacity], tjz[batch_capacity];
};

// Evaluates lanes [0, count) of b; count must be a multiple of 8 (pad with copies of a
// real lane). Updates the history arrays in place.
template <RollingModel R, bool LimitForce, bool Wall = false>
inline void hertz_mindlin_batch(PairBatch& b, int count, double dt) {
#pragma omp simd
  for (int a = 0; a < count; ++a) {
    double enx, eny, enz, delta, r_star, m_star, c_i, c_j;
    if constexpr (Wall) {
      enx = b.dx[a]; eny = b.dy[a]; enz = b.dz[a];
      delta = b.delta[a];
      r_star = b.ri[a];
      m_star = b.mi[a];
      c_i = b.ri[a] - 0.5 * delta;
      c_j = 0.0;
    } else {
      // geometry: en = d/|d|, delta = R_i + R_j - |d|, 1/R* = 1/R_i + 1/R_j, 1/m* = 1/m_i + 1/m_j
      const double d = std::sqrt(b.dx[a] * b.dx[a] + b.dy[a] * b.dy[a] + b.dz[a] * b.dz[a]);
      const double inv_d = 1.0 / d;
      enx = b.dx[a] * inv_d; eny = b.dy[a] * inv_d; enz = b.dz[a] * inv_d;
      const double rsum = b.ri[a] + b.rj[a];
      delta = rsum - d;
      r_star = b.ri[a] * b.rj[a] / rsum;
      m_star = b.mi[a] * b.mj[a] / (b.mi[a] + b.mj[a]);
      c_i = b.ri[a] - 0.5 * delta;
      c_j = b.rj[a] - 0.5 * delta;
    }
    const double sqrt_rd = std::sqrt(r_star * delta);         // sqrt(R* delta)
    const double sqrt_m_sqrt_rd = std::sqrt(m_star * sqrt_rd);  // sqrt(m* sqrt(R* delta))

    // Hertz normal: k_n = (4/3) Y* sqrt(R* delta), F_n = k_n delta - gamma_n vn
    const double k_n = (4.0 / 3.0) * b.y_star[a] * sqrt_rd;
    const double gamma_n = b.damp_n[a] * sqrt_m_sqrt_rd;
    const double vn = b.vx[a] * enx + b.vy[a] * eny + b.vz[a] * enz;
    double fn = k_n * delta - gamma_n * vn;
    if constexpr (LimitForce) fn = std::max(fn, 0.0);

    // Mindlin tangential: vtr = vt - (c_i w_i + c_j w_j) x en; s += vtr dt, projected; cap mu|F_n|
    const double k_t = 8.0 * b.g_star[a] * sqrt_rd;
    const double lx = b.wix[a] * c_i + b.wjx[a] * c_j, ly = b.wiy[a] * c_i + b.wjy[a] * c_j,
                 lz = b.wiz[a] * c_i + b.wjz[a] * c_j;
    const double vtrx = (b.vx[a] - enx * vn) - (ly * enz - lz * eny);
    const double vtry = (b.vy[a] - eny * vn) - (lz * enx - lx * enz);
    const double vtrz = (b.vz[a] - enz * vn) - (lx * eny - ly * enx);
    double sx = b.sx[a] + vtrx * dt, sy = b.sy[a] + vtry * dt, sz = b.sz[a] + vtrz * dt;
    const double s_n = sx * enx + sy * eny + sz * enz;
    sx -= enx * s_n; sy -= eny * s_n; sz -= enz * s_n;
    double ftx = sx * -k_t, fty = sy * -k_t, ftz = sz * -k_t;
    const double ft2 = ftx * ftx + fty * fty + ftz * ftz;
    const double cap = b.mu[a] * std::abs(fn);
    const bool slide = ft2 > cap * cap;
    const double slide_scale = cap / std::sqrt(slide ? ft2 : 1.0);
    const double damp = b.damp_t[a] * sqrt_m_sqrt_rd;  // gamma_t
    ftx = slide ? ftx * slide_scale : ftx - vtrx * damp;
    fty = slide ? fty * slide_scale : fty - vtry * damp;
    ftz = slide ? ftz * slide_scale : ftz - vtrz * damp;
    const double back = -1.0 / k_t;  // sliding: s = -Ft / k_t
    b.sx[a] = slide ? ftx * back : sx;
    b.sy[a] = slide ? fty * back : sy;
    b.sz[a] = slide ? ftz * back : sz;

    b.fx[a] = enx * fn + ftx;
    b.fy[a] = eny * fn + fty;
    b.fz[a] = enz * fn + ftz;
    // torques -c (en x Ft)
    const double cx = eny * ftz - enz * fty, cy = enz * ftx - enx * ftz, cz = enx * fty - eny * ftx;
    double tix = cx * -c_i, tiy = cy * -c_i, tiz = cz * -c_i;
    double tjx = cx * -c_j, tjy = cy * -c_j, tjz = cz * -c_j;

    const double wrx = b.wix[a] - b.wjx[a], wry = b.wiy[a] - b.wjy[a], wrz = b.wiz[a] - b.wjz[a];
    if constexpr (R == RollingModel::epsd2) {
      // k_r = k_t R*^2; M += k_r wr dt (torsion removed); |M| <= mu_r R* |F_n|; torque on i -M
      const double wr_n = wrx * enx + wry * eny + wrz * enz;
      const double kdt = k_t * r_star * r_star * dt;
      double mx = b.rx[a] + (wrx - enx * wr_n) * kdt, my = b.ry[a] + (wry - eny * wr_n) * kdt,
             mz = b.rz[a] + (wrz - enz * wr_n) * kdt;
      const double m_max = b.mu_r[a] * r_star * std::abs(fn);
      const double m2 = mx * mx + my * my + mz * mz;
      const bool capped = m2 > m_max * m_max;
      const double roll_scale = capped ? m_max / std::sqrt(capped ? m2 : 1.0) : 1.0;
      mx *= roll_scale; my *= roll_scale; mz *= roll_scale;
      b.rx[a] = mx; b.ry[a] = my; b.rz[a] = mz;
      tix -= mx; tiy -= my; tiz -= mz;
      tjx += mx; tjy += my; tjz += mz;
    } else if constexpr (R == RollingModel::cdt) {
      // torque on i -mu_r R* (k_n delta) (w - (w.en) en) / |w|, zero when w = 0
      const double wmag = std::sqrt(wrx * wrx + wry * wry + wrz * wrz);
      const double w_n = wrx * enx + wry * eny + wrz * enz;
      const double f = wmag > 0.0 ? -b.mu_r[a] * r_star * k_n * delta / (wmag > 0.0 ? wmag : 1.0) : 0.0;
      const double ttx = (wrx - enx * w_n) * f, tty = (wry - eny * w_n) * f, ttz = (wrz - enz * w_n) * f;
      tix += ttx; tiy += tty; tiz += ttz;
      tjx -= ttx; tjy -= tty; tjz -= ttz;
    } else {
      (void)wrx; (void)wry; (void)wrz;
    }
    b.tix[a] = tix; b.tiy[a] = tiy; b.tiz[a] = tiz;
    b.tjx[a] = tjx; b.tjy[a] = tjy; b.tjz[a] = tjz;
  }
}

}  // namespace grancal::contact
