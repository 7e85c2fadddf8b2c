// A dense bed settled in a closed horizontal cylinder (a drum at rest, ~30% full as in the
// seed thesis). Checks: forces do not depend on how the neighbour list is maintained (skin
// rule or rebuild every step, with or without re-sorting) nor on the thread count, to 1e-9
// relative per particle id; the walls carry the bed's weight.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "grancal/core/random.hpp"
#include "grancal/sim/step.hpp"
#include "scenes.hpp"

using namespace grancal;
using namespace grancal::verification;

namespace {

constexpr double r_min = 1.5e-3, r_max = 2.1e-3;
constexpr double drum_radius = 25e-3, drum_half_length = 10e-3;
constexpr double settle_time = 0.35;  // [s]
constexpr double fall_speed = 1.0;    // impact speed scale for the timestep [m/s]

SceneSpec drum_spec(const NeighborSettings& nb) {
  SceneSpec spec = one_type_scene(soft(), soft_wall(), {0.3, 0.5, 0.1}, RollingModel::epsd2,
                                  {0.0, 0.0, -standard_gravity}, 0.2 * r_min);
  spec.neighbor = nb;
  spec.neighbor.skin = nb.skin > 0.0 ? nb.skin : 0.2 * r_min;
  CylinderWall drum;
  drum.center = {};
  drum.axis = {0.0, 1.0, 0.0};
  drum.radius = drum_radius;
  drum.half_length = drum_half_length;
  drum.type = 1;
  spec.cylinders.push_back(drum);
  return spec;
}

Model drum_model(const NeighborSettings& nb) { return compile_with_recommended_dt(drum_spec(nb), r_min, fall_speed); }

// Spheres on a 4.5 mm lattice filling the drum, radii uniform in [r_min, r_max] (seeded).
void fill_drum(State& s) {
  Random rng(20220);
  const double h = 4.5e-3, reach = drum_radius - r_max;
  for (double y = -6.75e-3; y < drum_half_length - r_max; y += h)
    for (double x = -reach; x <= reach; x += h)
      for (double z = -reach; z <= reach; z += h)
        if (x * x + z * z < reach * reach)
          s.particles.add(0, rng.uniform(r_min, r_max), soft().density, {x, y, z},
                          {rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05), rng.uniform(-0.05, 0.05)});
}

NeighborSettings unsorted() {
  NeighborSettings nb;
  nb.sort_every = 0;
  return nb;
}

// Settled with sort_every = 0: the arrays stay in insertion (lattice) order, which the fall
// scrambles, so a variant that re-sorts permutes nearly every particle at its first rebuild.
struct SettledBed {
  NeighborSettings nb = unsorted();  // skin rule, arrays left in insertion order
  Model model = drum_model(nb);
  State state;
};

// Settled once for the whole suite (with one thread, so that the start state is reproducible).
const SettledBed& settled_bed() {
  static const std::unique_ptr<SettledBed> bed = [] {
    auto b = std::make_unique<SettledBed>();
    const ScopedThreads one_thread(1);
    fill_drum(b->state);
    run_steps(b->model, b->state, static_cast<std::int64_t>(settle_time / b->model.dt));
    return b;
  }();
  return *bed;
}

struct Snapshot {
  std::map<ParticleId, Vec3> f, t, x;
  std::int64_t builds = 0;
};

// Runs `steps` from the settled state with the given neighbour settings and thread count.
Snapshot run_variant(const NeighborSettings& nb, int threads, int steps) {
  const Model model = drum_model(nb);
  State s = settled_bed().state;
  const std::int64_t builds0 = s.neighbor.builds;
  {
    const ScopedThreads scoped(threads);
    run_steps(model, s, steps);
  }
  Snapshot out;
  const auto& p = s.particles;
  for (int i = 0; i < p.size(); ++i) {
    out.f[p.id[i]] = p.f[i];
    out.t[p.id[i]] = p.t[i];
    out.x[p.id[i]] = p.x[i];
  }
  out.builds = s.neighbor.builds - builds0;
  return out;
}

// Largest per-particle difference, relative to the particle's weight m g (force) and m g R
// (torque) or to the force itself where larger.
void expect_same_forces(const Snapshot& a, const Snapshot& b, const char* what) {
  const auto& p = settled_bed().state.particles;
  double worst_f = 0.0, worst_t = 0.0, worst_x = 0.0;
  for (int i = 0; i < p.size(); ++i) {
    const ParticleId pid = p.id[i];
    const double weight = p.mass[i] * standard_gravity;
    worst_f = std::max(worst_f, relative_difference(a.f.at(pid), b.f.at(pid), std::max(weight, norm(a.f.at(pid)))));
    worst_t = std::max(worst_t, relative_difference(a.t.at(pid), b.t.at(pid),
                                                    std::max(weight * p.radius[i], norm(a.t.at(pid)))));
    worst_x = std::max(worst_x, relative_difference(a.x.at(pid), b.x.at(pid), p.radius[i]));
  }
  EXPECT_LT(worst_f, 1e-9) << what << " (force)";
  EXPECT_LT(worst_t, 1e-9) << what << " (torque)";
  EXPECT_LT(worst_x, 1e-9) << what << " (position / radius)";
}

constexpr int compare_steps = 400;

NeighborSettings settings(bool every_step, int sort_every, double skin = 0.0) {
  NeighborSettings nb;
  nb.rebuild_every_step = every_step;
  nb.sort_every = sort_every;
  nb.skin = skin;
  return nb;
}

}  // namespace

TEST(SettledBed, IsDenseAndAtRest) {
  const State& s = settled_bed().state;
  const int n = s.particles.size();
  ASSERT_GT(n, 250);
  EXPECT_GT(s.contact_count(), 2 * n) << "a dense bed has several contacts per particle";
  // at rest: mean speed below 1% of the fall speed sqrt(g d)
  const double ke = translational_energy(s.particles);
  double mass = 0.0;
  for (double m : s.particles.mass) mass += m;
  EXPECT_LT(std::sqrt(2.0 * ke / mass), 0.01 * std::sqrt(standard_gravity * 2.0 * r_min));
}

// Rebuilding every step (histories carried over at every rebuild, arrays re-sorted each time)
// must give the forces of the skin rule: the list only adds pairs that are not touching.
TEST(SettledBed, SkinRuleMatchesRebuildEveryStep) {
  const Snapshot every = run_variant(settings(true, 1), 1, compare_steps);
  const Snapshot skin = run_variant(settings(false, 1, 0.002 * r_min), 1, compare_steps);
  EXPECT_EQ(every.builds, compare_steps);
  EXPECT_GT(skin.builds, 0) << "the small skin should trigger rebuilds";
  EXPECT_LT(skin.builds, compare_steps);
  expect_same_forces(every, skin, "skin rule vs every step");
}

TEST(SettledBed, ResortingDoesNotChangeForces) {
  const Snapshot sorted = run_variant(settings(true, 1), 1, compare_steps);
  const Snapshot unsorted = run_variant(settings(true, 0), 1, compare_steps);
  expect_same_forces(sorted, unsorted, "sort_every = 1 vs 0");
}

TEST(SettledBed, TwoThreadsMatchOne) {
  const Snapshot one = run_variant(settings(false, 1), 1, compare_steps);
  const Snapshot two = run_variant(settings(false, 1), 2, compare_steps);
  expect_same_forces(one, two, "1 vs 2 threads (skin rule)");
  const Snapshot two_every = run_variant(settings(true, 0), 2, compare_steps);
  expect_same_forces(one, two_every, "1 thread skin rule vs 2 threads, every step, unsorted");
}

// Wall loads: the particles' equations of motion give sum(loads on walls) = M g - sum(m a)
// exactly (pair forces cancel in pairs); at rest sum(m a) ~ 0, so the drum carries M g (0.5%).
TEST(SettledBed, WallsCarryTheWeight) {
  const ScopedThreads one_thread(1);
  const Model& model = settled_bed().model;
  State s = settled_bed().state;
  run_steps(model, s, 10);
  const auto& p = s.particles;
  Vec3 load{}, net{};
  double mass = 0.0;
  for (const WallLoad& l : s.wall_loads) load += l.force;
  for (int i = 0; i < p.size(); ++i) {
    net += p.f[i];
    mass += p.mass[i];
  }
  const Vec3 weight = model.gravity * mass;
  EXPECT_LT(norm(load + net - weight), 1e-9 * norm(weight)) << "momentum balance of the loads";
  EXPECT_NEAR(load.z, weight.z, 0.005 * norm(weight));
  EXPECT_NEAR(load.x, 0.0, 0.005 * norm(weight));
  EXPECT_NEAR(load.y, 0.0, 0.005 * norm(weight));
}
