// Head-on impacts against closed forms (PHYSICS.md "Normal force"): the restitution of the
// damped Hertz law, momentum conservation, and the elastic Hertz contact duration and peak
// overlap. Runs use the engine's recommended timestep, min(0.2 t_R, t_c / 50), except where a test says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "grancal/sim/step.hpp"
#include "scenes.hpp"

using namespace grancal;
using namespace grancal::verification;

namespace {

struct Impact {
  double restitution = 0.0;     // separation speed / approach speed
  double contact_time = 0.0;    // overlap > 0, end interpolated linearly between steps
  double peak_overlap = 0.0;
  double momentum_error = 0.0;  // |p_after - p_before| / (|p_i| + |p_j|) before
};

// Steps until the overlap (a function of the state) has been positive and is negative again.
template <typename Overlap>
double run_contact(const Model& model, State& s, Overlap overlap, double& peak) {
  double last = overlap();
  for (int k = 0; k < 100000; ++k) {
    step(model, s);
    const double d = overlap();
    peak = std::max(peak, d);
    if (d <= 0.0 && peak > 0.0) return s.time - model.dt * d / (d - last);  // linear zero crossing
    last = d;
  }
  ADD_FAILURE() << "the contact did not end";
  return 0.0;
}

// A sphere of radius r touching the plane z = 0 at t = 0 and moving into it at speed u, with
// the recommended timestep divided by `refine`.
Impact wall_impact(const Material& mat, const Material& wall, double r, double e, double u, double refine = 1.0) {
  SceneSpec spec = one_type_scene(mat, wall, {e, 0.5, 0.0}, RollingModel::none, {}, 0.2 * r);
  spec.planes.push_back(PlaneWall{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 1, {}});
  spec.dt = recommended_dt(spec, r, u) / refine;
  const Model model = compile_model(spec);
  State s;
  s.particles.add(0, r, mat.density, {0.0, 0.0, r}, {0.0, 0.0, -u});
  auto& p = s.particles;
  Impact out;
  out.contact_time = run_contact(model, s, [&] { return p.radius[0] - p.x[0].z; }, out.peak_overlap);
  out.restitution = p.v[0].z / u;
  return out;
}

// Sphere i (radius ri, density rhoi) moving at +ui along x hits sphere j moving at -uj; they
// touch at t = 0.
Impact sphere_impact(double ri, double rhoi, double rj, double rhoj, double e, double ui, double uj, double refine = 1.0) {
  Material mi = soft(), mj = soft();
  mi.density = rhoi;
  mj.density = rhoj;
  mj.name = "soft_j";
  SceneSpec spec;
  spec.materials = {mi, mj};
  spec.pairs = {{0, 0, {e, 0.5, 0.0}}, {0, 1, {e, 0.5, 0.0}}, {1, 1, {e, 0.5, 0.0}}};
  spec.law.rolling = RollingModel::none;
  spec.gravity = {};
  spec.neighbor.skin = 0.2 * std::min(ri, rj);
  spec.dt = 1.0;
  const double u = ui + uj;
  {  // recommended dt over both types
    const Model probe = compile_model(spec);
    spec.dt = assess_timestep(probe, {ri, rj}, u).recommended_dt() / refine;
  }
  const Model model = compile_model(spec);
  enforce_timestep(assess_timestep(model, {ri, rj}, u), false);
  State s;
  const ParticleId a = s.particles.add(0, ri, rhoi, {-ri, 0.0, 0.0}, {ui, 0.0, 0.0});
  const ParticleId b = s.particles.add(1, rj, rhoj, {rj, 0.0, 0.0}, {-uj, 0.0, 0.0});
  auto& p = s.particles;
  const double ma = sphere_mass(rhoi, ri), mb = sphere_mass(rhoj, rj);
  const Vec3 p_before{ma * ui - mb * uj, 0.0, 0.0};
  Impact out;
  out.contact_time = run_contact(model, s, [&] { return p.radius[0] + p.radius[1] - norm(p.x[0] - p.x[1]); },
                                 out.peak_overlap);
  const int ia = slot_of(p, a), ib = slot_of(p, b);
  out.restitution = (p.v[ib].x - p.v[ia].x) / u;
  const Vec3 p_after = p.v[ia] * p.mass[ia] + p.v[ib] * p.mass[ib];
  out.momentum_error = norm(p_after - p_before) / (ma * ui + mb * uj);
  return out;
}

// Hertz (elastic) closed forms, PHYSICS.md "Timestep" and probe.hpp:
//   t_c = 2.87 (m*^2 / (R* Y*^2 u))^(1/5),   delta_max = (15 m* u^2 / (16 Y* sqrt(R*)))^(2/5)
double hertz_time(double m_star, double r_star, double y_star, double u) {
  return 2.87 * std::pow(m_star * m_star / (r_star * y_star * y_star * u), 0.2);
}
double hertz_peak(double m_star, double r_star, double y_star, double u) {
  return std::pow(15.0 * m_star * u * u / (16.0 * y_star * std::sqrt(r_star)), 0.4);
}
}  // namespace

// Damped Hertz (beta = ln e / sqrt(ln^2 e + pi^2), gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*))
// returns the set restitution e independently of the impact speed: |v_out| / |v_in| = e, 1%.
// This is a property of the continuous model; the integration error in e is first order in
// dt (LowRestitutionErrorIsFirstOrderInDt), so the check resolves the contact with
// restitution_refine x the recommended number of steps (200 per contact instead of 50).
constexpr double restitution_refine = 4.0;

TEST(WallImpact, RestitutionMatchesSetValue) {
  const ScopedThreads one_thread(1);
  for (double e : {0.16, 0.5, 0.9}) {
    for (double u : {0.1, 0.5, 2.0}) {
      const Impact r = wall_impact(sugar(), sugar_wall(), sugar_radius, e, u, restitution_refine);
      EXPECT_NEAR(r.restitution, e, 0.01 * e) << "e = " << e << ", u = " << u
                                              << " m/s (at e = 0.16 see LowRestitutionErrorIsFirstOrderInDt)";
    }
  }
}

// Why e = 0.16 misses 1% at the recommended dt (t_c / 50): velocity Verlet evaluates the
// damping -gamma_n vn with the half-step velocity v(t + dt/2) (as LIGGGHTS nve/sphere does),
// so the dissipated impulse carries an O(dt) error. Halving dt halves the restitution error
// (first order), and at a quarter of the recommended dt the set e is met within 1%.
TEST(WallImpact, LowRestitutionErrorIsFirstOrderInDt) {
  const double e = 0.16;
  double err[3];
  for (int k = 0; k < 3; ++k) err[k] = wall_impact(sugar(), sugar_wall(), sugar_radius, e, 0.5, 1 << k).restitution - e;
  EXPECT_LT(err[0], 0.0) << "too little rebound: the lagged damping over-dissipates";
  EXPECT_NEAR(err[0] / err[1], 2.0, 0.4) << "first order: err(dt) / err(dt/2) = 2";
  EXPECT_NEAR(err[1] / err[2], 2.0, 0.4) << "first order: err(dt/2) / err(dt/4) = 2";
  EXPECT_LT(std::abs(err[2]), 0.01 * e) << "at dt/4 within 1%";
}

// Head-on sphere-sphere, equal masses: momentum m_i v_i + m_j v_j conserved to 1e-10
// (relative) since the pair force is applied as +F on i and -F on j; restitution
// (v_j' - v_i') / (v_i - v_j) = e within 1%.
TEST(SphereImpact, EqualMassesConserveMomentumAndRestitution) {
  const ScopedThreads one_thread(1);
  for (double e : {0.16, 0.5, 0.9}) {
    const Impact r = sphere_impact(5e-3, 2500.0, 5e-3, 2500.0, e, 0.3, 0.2, restitution_refine);
    EXPECT_LT(r.momentum_error, 1e-10) << "e = " << e;
    EXPECT_NEAR(r.restitution, e, 0.01 * e) << "e = " << e << " (at e = 0.16 see WallImpact.LowRestitutionErrorIsFirstOrderInDt)";
  }
}

// Unequal masses (radius ratio 2, density ratio 3: mass ratio 24), same checks.
TEST(SphereImpact, UnequalMassesConserveMomentumAndRestitution) {
  const ScopedThreads one_thread(1);
  for (double e : {0.16, 0.5, 0.9}) {
    const Impact r = sphere_impact(5e-3, 2500.0, 2.5e-3, 7500.0 / 9.0, e, 0.05, 0.4, restitution_refine);
    EXPECT_LT(r.momentum_error, 1e-10) << "e = " << e;
    EXPECT_NEAR(r.restitution, e, 0.01 * e) << "e = " << e << " (at e = 0.16 see WallImpact.LowRestitutionErrorIsFirstOrderInDt)";
  }
}

// Elastic (e = 1) wall impact: t_c and delta_max of Hertz theory within 2%; wall contact has
// R* = R_i, m* = m_i.
TEST(HertzImpact, ElasticWallContactTimeAndPeakOverlap) {
  const ScopedThreads one_thread(1);
  for (double u : {0.2, 1.0}) {
    const Impact r = wall_impact(sugar(), sugar_wall(), sugar_radius, 1.0, u);
    const double m = sphere_mass(sugar().density, sugar_radius);
    const double ys = y_star_of(sugar(), sugar_wall());
    EXPECT_NEAR(r.contact_time, hertz_time(m, sugar_radius, ys, u), 0.02 * hertz_time(m, sugar_radius, ys, u));
    EXPECT_NEAR(r.peak_overlap, hertz_peak(m, sugar_radius, ys, u), 0.02 * hertz_peak(m, sugar_radius, ys, u));
    EXPECT_NEAR(r.restitution, 1.0, 0.01);
  }
}

// Elastic sphere-sphere of unequal size: the same closed forms with R* and m* of the pair.
TEST(HertzImpact, ElasticSphereContactTimeAndPeakOverlap) {
  const ScopedThreads one_thread(1);
  const double ri = 5e-3, rj = 3e-3, rho = 2500.0, u = 0.6;
  const Impact r = sphere_impact(ri, rho, rj, rho, 1.0, 0.4, 0.2);
  const double mi = sphere_mass(rho, ri), mj = sphere_mass(rho, rj);
  const double m_star = mi * mj / (mi + mj), r_star = ri * rj / (ri + rj);
  const double ys = y_star_of(soft(), soft());
  EXPECT_NEAR(r.contact_time, hertz_time(m_star, r_star, ys, u), 0.02 * hertz_time(m_star, r_star, ys, u));
  EXPECT_NEAR(r.peak_overlap, hertz_peak(m_star, r_star, ys, u), 0.02 * hertz_peak(m_star, r_star, ys, u));
  EXPECT_LT(r.momentum_error, 1e-10);
}
