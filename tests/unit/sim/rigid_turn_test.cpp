// turn_rigidly: a bed in contact, turned about the axis of a spinning drum-like cylinder
// (capped, so symmetric about its axis), must be the same bed turned: every force and torque
// is the turned one (the Hertz-Mindlin law of PHYSICS.md is covariant under a rotation when
// its history vectors turn too), and so is the motion that follows.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "grancal/core/error.hpp"
#include "grancal/sim/rigid_turn.hpp"
#include "grancal/sim/step.hpp"

using namespace grancal;

namespace {

const Vec3 axis{0.0, 1.0, 0.0};
const Vec3 center{0.0, 0.001, 0.0};
// the lattice's outermost sites (5, 2) mm from the axis and its end layers at +-3 mm touch
// the side and the end discs
constexpr double drum_radius = 0.005888, half_depth = 0.003498;

Model drum_model() {
  SceneSpec s;
  s.materials = {{"sugar", 1570.0, 4.5e8, 0.252, false}, {"wall", 0.0, 4.5e8, 0.252, true}};
  s.pairs = {{0, 0, {0.16, 0.5, 1.0}}, {0, 1, {0.16, 0.5, 0.0}}};
  s.dt = 1e-6;
  s.neighbor.skin = 1e-4;
  s.gravity = {};  // gravity does not turn with the bed
  CylinderWall cyl;
  cyl.center = center;
  cyl.axis = axis;
  cyl.radius = drum_radius;
  cyl.half_length = half_depth;
  cyl.caps = true;
  cyl.type = 1;
  cyl.spin.omega = 3.0;
  s.cylinders.push_back(cyl);
  return compile_model(s);
}

// Spheres on a jittered 1 mm lattice, overlapping their neighbours and the walls by up to
// about 1 % of a radius, with random velocities and spins.
State packed_bed() {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  State s;
  for (int ix = -6; ix <= 6; ++ix)
    for (int iy = -3; iy <= 3; ++iy)
      for (int iz = -6; iz <= 6; ++iz) {
        const double ri = 0.0005 * (1.0 + 0.004 * pos(rng));
        const Vec3 c = center + Vec3{ix * 1e-3, iy * 1e-3, iz * 1e-3} + Vec3{u(rng), u(rng), u(rng)} * 2e-6;
        const Vec3 rel = c - center;
        const double reach = drum_radius - 0.99 * ri;
        if (rel.x * rel.x + rel.z * rel.z > reach * reach || std::abs(rel.y) > half_depth - 0.99 * ri) continue;
        s.particles.add(0, ri, 1570.0, c, {u(rng) * 0.05, u(rng) * 0.05, u(rng) * 0.05},
                        {u(rng) * 20.0, u(rng) * 20.0, u(rng) * 20.0});
      }
  return s;
}

std::map<ParticleId, int> slots(const State& s) {
  std::map<ParticleId, int> m;
  for (int i = 0; i < s.particles.size(); ++i) m[s.particles.id[i]] = i;
  return m;
}

double scale_of(const std::vector<Vec3>& v) {
  double m = 0.0;
  for (const Vec3& a : v) m = std::max(m, norm(a));
  return m;
}

// Every particle of `turned` is that of `plain` turned by angle: position (about the axis
// point), velocity, spin, force and torque, to `rel` of each quantity's largest value.
void expect_turned(const State& plain, const State& turned, double angle, double rel) {
  const ParticleStore &p = plain.particles, &q = turned.particles;
  ASSERT_EQ(p.size(), q.size());
  const auto at = slots(turned);
  const double fs = scale_of(p.f), ts = scale_of(p.t), vs = scale_of(p.v), ws = scale_of(p.w);
  ASSERT_GT(fs, 0.0);
  ASSERT_GT(ts, 0.0);
  for (int i = 0; i < p.size(); ++i) {
    const int k = at.at(p.id[i]);
    EXPECT_LT(norm(q.x[k] - (center + rotate(p.x[i] - center, axis, angle))), 1e-12) << "id " << p.id[i];
    EXPECT_LT(norm(q.v[k] - rotate(p.v[i], axis, angle)), rel * vs) << "id " << p.id[i];
    EXPECT_LT(norm(q.w[k] - rotate(p.w[i], axis, angle)), rel * ws) << "id " << p.id[i];
    EXPECT_LT(norm(q.f[k] - rotate(p.f[i], axis, angle)), rel * fs) << "id " << p.id[i];
    EXPECT_LT(norm(q.t[k] - rotate(p.t[i], axis, angle)), rel * ts) << "id " << p.id[i];
  }
}

TEST(TurnRigidly, TheTurnedBedFeelsTheTurnedForcesAndMovesAsTheTurnedBed) {
  const Model model = drum_model();
  State plain = packed_bed();
  run_steps(model, plain, 30);  // tangential and rolling springs loaded, wall histories too
  ASSERT_GT(plain.pairs.contacts(), plain.particles.size());  // a packed bed: more contacts than particles
  int shear_loaded = 0;
  for (const PairHistory& h : plain.pairs.history) shear_loaded += norm(h.shear) > 0.0;
  ASSERT_GT(shear_loaded, 100);
  int wall_loaded = 0;
  for (const PairHistory& h : plain.wall_history) wall_loaded += norm(h.shear) > 0.0;
  ASSERT_GT(wall_loaded, 20);
  const double angle = 0.83;  // 47.6 deg
  State turned = plain;
  turn_rigidly(turned, center, axis, angle);
  // the forces at the turned positions, histories read and not advanced
  compute_forces(model, plain, false);
  compute_forces(model, turned, false);
  // to round-off: the turned positions are rounded (about 1e-18 m against overlaps of
  // about 5e-6 m), and the contact forces that cancel in a particle's net force are some
  // ten times larger than it, so 1e-10 of the largest net force is round-off; a history
  // left unturned would be off by its whole size (order 1 of the tangential force)
  expect_turned(plain, turned, angle, 1e-10);
  // and the motion after: the two differ by round-off only (their summation orders differ
  // after the re-sort), so their difference stays far below the overlaps of ~5 um
  run_steps(model, plain, 200);
  run_steps(model, turned, 200);
  expect_turned(plain, turned, angle, 1e-9);
}

TEST(TurnRigidly, ATurnOfZeroChangesNothingAndABadAxisIsRefused) {
  const Model model = drum_model();
  State plain = packed_bed();
  run_steps(model, plain, 5);
  State same = plain;
  turn_rigidly(same, center, axis, 0.0);
  EXPECT_EQ(same.particles.x, plain.particles.x);
  EXPECT_FALSE(same.neighbor.dirty);
  EXPECT_THROW(turn_rigidly(same, center, Vec3{0.0, 2.0, 0.0}, 0.5), Error);
  EXPECT_THROW(turn_rigidly(same, center, axis, NAN), Error);
}

}  // namespace
