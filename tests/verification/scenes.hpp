#pragma once
// Small scene builders shared by the verification tests: materials, a one-type scene with an
// optional wall type, the engine's recommended timestep, and look-up by stable id.
#include <omp.h>

#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "grancal/core/constants.hpp"
#include "grancal/model/model.hpp"
#include "grancal/model/timestep.hpp"
#include "grancal/sim/state.hpp"

namespace grancal::verification {

// The seed thesis's granulated sugar (DATA.md, Case 1: radius 0.53 mm, 1570 kg/m^3,
// Y = 4.5e8 Pa, nu = 0.252, e = 0.16); the drum wall gets the particles' properties.
inline Material sugar() { return {"sugar", 1570.0, 4.5e8, 0.252, false}; }
inline Material sugar_wall() { return {"wall", 0.0, 4.5e8, 0.252, true}; }
inline constexpr double sugar_radius = 0.53e-3;

// A soft, large test sphere (5 mm, glass-like density, Y = 1e7 Pa): the closed forms do not
// depend on the material, and its long contact times keep the slower tests to few steps.
inline Material soft() { return {"soft", 2500.0, 1.0e7, 0.25, false}; }
inline Material soft_wall() { return {"soft_wall", 0.0, 1.0e7, 0.25, true}; }

inline double sphere_mass(double density, double r) { return density * 4.0 / 3.0 * pi * r * r * r; }

// 1/Y* = (1-nu_i^2)/Y_i + (1-nu_j^2)/Y_j
inline double y_star_of(const Material& a, const Material& b) {
  return 1.0 / ((1.0 - a.poisson_ratio * a.poisson_ratio) / a.youngs_modulus +
                (1.0 - b.poisson_ratio * b.poisson_ratio) / b.youngs_modulus);
}

// Hertz resting overlap on a flat wall: m g = (4/3) Y* sqrt(R) delta^(3/2)
//   =>  delta = (3 m g / (4 Y* sqrt(R)))^(2/3)
inline double hertz_resting_overlap(double m, double r, double y_star, double g) {
  return std::pow(3.0 * m * g / (4.0 * y_star * std::sqrt(r)), 2.0 / 3.0);
}

// Material 0: the particles, material 1: the walls; pairs 0-0 and 0-1 share `pair`.
inline SceneSpec one_type_scene(const Material& particle, const Material& wall, const PairCoefficients& pair,
                                RollingModel rolling, const Vec3& gravity, double skin) {
  SceneSpec spec;
  spec.materials = {particle, wall};
  spec.pairs.push_back({0, 0, pair});
  spec.pairs.push_back({0, 1, pair});
  spec.law.rolling = rolling;
  spec.gravity = gravity;
  spec.neighbor.skin = skin;
  return spec;
}

// The engine's recommended timestep, min(0.2 t_R, t_c / 50), for the scene's particle type 0
// with smallest radius r at the given impact speed (model/timestep.hpp).
inline double recommended_dt(const SceneSpec& spec, double r, double impact_speed) {
  SceneSpec probe = spec;
  probe.dt = 1.0;  // any positive value: only the report's t_R and t_c are used
  const Model m = compile_model(probe);
  return assess_timestep(m, {r, 0.0}, impact_speed).recommended_dt();
}

// Compiles spec with the recommended timestep and enforces the engine's timestep rule.
inline Model compile_with_recommended_dt(SceneSpec spec, double r, double impact_speed) {
  spec.dt = recommended_dt(spec, r, impact_speed);
  Model m = compile_model(spec);
  enforce_timestep(assess_timestep(m, {r, 0.0}, impact_speed), false);
  return m;
}

// Runs a block with a given OpenMP thread count and restores the previous one. The small
// scenes run on one thread: with a handful of particles the fork/join of the engine's three
// parallel regions per step costs far more than the work on a shared machine.
class ScopedThreads {
 public:
  explicit ScopedThreads(int threads) : saved_(omp_get_max_threads()) { omp_set_num_threads(threads); }
  ~ScopedThreads() { omp_set_num_threads(saved_); }
  ScopedThreads(const ScopedThreads&) = delete;
  ScopedThreads& operator=(const ScopedThreads&) = delete;

 private:
  int saved_;
};

// Current slot of the particle with stable id pid (arrays are re-sorted at rebuilds).
inline int slot_of(const ParticleStore& p, ParticleId pid) {
  for (int i = 0; i < p.size(); ++i)
    if (p.id[static_cast<std::size_t>(i)] == pid) return i;
  throw std::logic_error("particle id not found");
}

// Relative difference |a - b| / scale for vectors.
inline double relative_difference(const Vec3& a, const Vec3& b, double scale) { return norm(a - b) / scale; }

}  // namespace grancal::verification
