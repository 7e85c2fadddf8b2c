// The force evaluation as a whole (batched SIMD law, thread ranges with ghost loads, wall
// candidates) against a brute-force reference: every pair of a random, overlapping bed and
// every particle against a plane and a capped cylinder, evaluated one by one with the scalar
// law of contact/hertz_mindlin.hpp. The two must agree to round-off on 1, 2 and 3 threads,
// histories included, over several steps (so that carried histories are compared too), on a
// bed of two types and sizes and on one of a single type and size (whose constants, radii
// and masses the engine fills into its batches once instead of gathering them per pair).
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <map>
#include <random>

#include "grancal/contact/hertz_mindlin.hpp"
#include "grancal/sim/step.hpp"

using namespace grancal;

namespace {

SceneSpec scene() {
  SceneSpec s;
  s.materials = {{"sugar", 1570.0, 4.5e8, 0.252, false}, {"big", 1570.0, 4.5e8, 0.252, false},
                 {"wall", 0.0, 2e9, 0.3, true}};
  s.pairs = {{0, 0, {0.16, 0.5, 1.0}}, {0, 1, {0.3, 0.3, 0.5}}, {1, 1, {0.5, 0.7, 0.2}},
             {0, 2, {0.16, 0.5, 0.0}}, {1, 2, {0.16, 0.4, 0.0}}};
  s.dt = 1e-6;
  s.neighbor.skin = 1e-4;
  s.planes.push_back(PlaneWall{{0.0, 0.0, -0.005}, {0.0, 0.0, 1.0}, 2, {}});
  CylinderWall cyl;
  cyl.center = {};
  cyl.axis = {0.0, 1.0, 0.0};
  cyl.radius = 0.008;
  cyl.half_length = 0.004;
  cyl.type = 2;
  cyl.spin.omega = 3.0;
  s.cylinders.push_back(cyl);
  return s;
}

// A dense bed in the cylinder: spheres of 0.5 mm (and a second type of 0.505 mm) on a
// jittered cubic lattice of 1 mm, so that about half of the lattice neighbours overlap, by
// up to ~1 % of a radius; random velocities and spins. The outer spheres touch the walls.
// monodisperse: every sphere of type 0 and exactly 0.5 mm (the engine's one-size path).
State random_bed(unsigned seed, bool monodisperse = false) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), pos(0.0, 1.0);
  State s;
  const double a = 1e-3;
  for (int ix = -8; ix <= 8; ++ix)
    for (int iy = -4; iy <= 4; ++iy)
      for (int iz = -8; iz <= 8; ++iz) {
        const bool big = !monodisperse && pos(rng) < 0.2;
        const double ri = monodisperse ? 0.0005 : big ? 0.000505 : 0.0005 * (1.0 + 0.004 * pos(rng));
        const Vec3 c = Vec3{ix * a, iy * a, iz * a} + Vec3{u(rng), u(rng), u(rng)} * 2e-6;
        // inside the walls, overlapping them by at most 1 % of a radius
        const double reach = 0.008 - 0.99 * ri;
        if (c.x * c.x + c.z * c.z > reach * reach || std::abs(c.y) > 0.004 - 0.99 * ri || c.z < -0.005 + 0.99 * ri)
          continue;
        s.particles.add(big ? 1 : 0, ri, 1570.0, c, {u(rng) * 0.1, u(rng) * 0.1, u(rng) * 0.1},
                        {u(rng) * 50.0, u(rng) * 50.0, u(rng) * 50.0});
      }
  return s;
}

struct Loads {
  std::map<ParticleId, Vec3> f, t;
};

// The reference: every pair (owner = smaller id, as the engine's list) and every wall
// feature, with the scalar law, histories kept in maps by id.
class Reference {
 public:
  Loads forces(const Model& m, const State& s) {
    const ParticleStore& p = s.particles;
    Loads out;
    std::map<ParticleId, int> slot;
    for (int i = 0; i < p.size(); ++i) {
      slot[p.id[i]] = i;
      out.f[p.id[i]] = m.gravity * p.mass[i];
      out.t[p.id[i]] = {};
    }
    for (auto a = slot.begin(); a != slot.end(); ++a)
      for (auto b = std::next(a); b != slot.end(); ++b) {
        const int i = a->second, j = b->second;
        const Vec3 dx = p.x[i] - p.x[j];
        const double d = norm(dx), rsum = p.radius[i] + p.radius[j];
        auto& h = pair_history_[{a->first, b->first}];
        if (d >= rsum) { h = {}; continue; }
        contact::Kinematics k;
        k.en = dx * (1.0 / d);
        k.delta = rsum - d;
        k.r_star = p.radius[i] * p.radius[j] / rsum;
        k.m_star = p.mass[i] * p.mass[j] / (p.mass[i] + p.mass[j]);
        k.c_i = p.radius[i] - 0.5 * k.delta;
        k.c_j = p.radius[j] - 0.5 * k.delta;
        k.vr = p.v[i] - p.v[j];
        k.w_lever = p.w[i] * k.c_i + p.w[j] * k.c_j;
        k.wr = p.w[i] - p.w[j];
        const contact::Result r =
            contact::hertz_mindlin<RollingModel::epsd2, false>(m.pairs(p.type[i], p.type[j]), k, m.dt, h);
        out.f[a->first] += r.force_i;
        out.t[a->first] += r.torque_i;
        out.f[b->first] -= r.force_i;
        out.t[b->first] += r.torque_j;
      }
    for (const auto& [id, i] : slot) {
      const PlaneWall& w = m.planes[0];
      const double dist = dot(p.x[i] - w.point, w.normal);
      wall(m, s, id, i, 0, w.type, w.normal, p.radius[i] - dist, {}, {}, out);
      const CylinderWall& c = m.cylinders[0];
      const Vec3 rel = p.x[i] - c.center;
      const double axial = dot(rel, c.axis);
      const Vec3 radial = rel - c.axis * axial;
      const double rr = norm(radial);
      const Vec3 omega = c.axis * c.spin.omega_at(s.time);
      const Vec3 side_point = c.center + c.axis * axial + radial * (c.radius / rr);
      wall(m, s, id, i, 1, c.type, radial * (-1.0 / rr), p.radius[i] + rr - c.radius, cross(omega, side_point - c.center),
           omega, out);
      for (int e = 0; e < 2; ++e) {
        const double sign = e == 0 ? -1.0 : 1.0;
        const double dist_e = c.half_length - sign * axial;
        const Vec3 en = c.axis * (-sign);
        const Vec3 point = p.x[i] - en * dist_e;
        wall(m, s, id, i, 2 + e, c.type, en, p.radius[i] - dist_e, cross(omega, point - c.center), omega, out);
      }
    }
    return out;
  }

 private:
  void wall(const Model& m, const State& s, ParticleId id, int i, int feature, int type, const Vec3& en, double delta,
            const Vec3& wall_v, const Vec3& /*wall_w*/, Loads& out) {
    const ParticleStore& p = s.particles;
    auto& h = wall_history_[{id, feature}];
    if (delta <= 0.0) { h = {}; return; }
    contact::Kinematics k;
    k.en = en;
    k.delta = delta;
    k.r_star = p.radius[i];
    k.m_star = p.mass[i];
    k.c_i = p.radius[i] - 0.5 * delta;
    k.c_j = 0.0;
    k.vr = p.v[i] - wall_v;
    k.w_lever = p.w[i] * k.c_i;
    k.wr = p.w[i];
    const contact::Result r = contact::hertz_mindlin<RollingModel::epsd2, false>(m.pairs(p.type[i], type), k, m.dt, h);
    out.f[id] += r.force_i;
    out.t[id] += r.torque_i;
  }
  std::map<std::pair<ParticleId, ParticleId>, PairHistory> pair_history_;
  std::map<std::pair<ParticleId, int>, PairHistory> wall_history_;
};

void expect_matches_reference(int threads, bool monodisperse = false) {
  const int saved = omp_get_max_threads();
  omp_set_num_threads(threads);
  const Model m = compile_model(scene());
  State s = random_bed(11, monodisperse);
  ASSERT_GT(s.particles.size(), 600);  // above the engine's threshold for threads
  Reference ref;
  int touching = 0;
  double max_rel = 0.0;
  for (int round = 0; round < 3; ++round) {
    compute_forces(m, s);
    // the path taken: one type and one size (constants, radii and masses filled once) or the general one
    EXPECT_EQ(s.neighbor.single_type >= 0, monodisperse);
    EXPECT_EQ(s.neighbor.uniform_radius, monodisperse ? 0.0005 : -1.0);
    const Loads want = ref.forces(m, s);
    const ParticleStore& p = s.particles;
    // scale of the forces: the largest contact force in the bed
    double f_scale = 0.0, t_scale = 0.0;
    for (const auto& [id, f] : want.f) f_scale = std::max(f_scale, norm(f));
    for (const auto& [id, t] : want.t) t_scale = std::max(t_scale, norm(t));
    for (int i = 0; i < p.size(); ++i) {
      const double ef = norm(p.f[i] - want.f.at(p.id[i])) / f_scale;
      const double et = norm(p.t[i] - want.t.at(p.id[i])) / t_scale;
      max_rel = std::max({max_rel, ef, et});
      EXPECT_LT(ef, 1e-12) << "force on id " << p.id[i] << ", round " << round << ", " << threads << " threads";
      EXPECT_LT(et, 1e-12) << "torque on id " << p.id[i] << ", round " << round << ", " << threads << " threads";
    }
    touching = s.contact_count();
    // move the bed a little (as a step would), without a list rebuild
    for (int i = 0; i < s.particles.size(); ++i) s.particles.x[i] += s.particles.v[i] * 2e-6;
    s.time += 2e-6;
  }
  // the bed must be a real test: many contacts, particle and wall
  EXPECT_GT(touching, 800);
  omp_set_num_threads(saved);
}

}  // namespace

TEST(Forces, MatchTheScalarLawOnOneThread) { expect_matches_reference(1); }
TEST(Forces, MatchTheScalarLawOnTwoThreads) { expect_matches_reference(2); }
TEST(Forces, MatchTheScalarLawOnThreeThreads) { expect_matches_reference(3); }
TEST(Forces, MatchTheScalarLawOnAMonodisperseBed) {
  expect_matches_reference(1, true);
  expect_matches_reference(2, true);
}
