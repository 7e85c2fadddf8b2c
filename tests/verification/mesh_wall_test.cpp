// A flat floor made of many triangles (a square grid, each cell split along its diagonal)
// against the analytic plane z = 0 (PlaneWall): the same sphere, started identically on
// each, must feel the same force and torque at every step, and the floor the same load,
// to 1e-9 relative. The sphere starts over a face, exactly over an axis-aligned edge, exactly
// over a diagonal edge and exactly over a vertex; resting, sliding (Coulomb, PHYSICS.md
// "Tangential force"), on a spinning floor, and rolling against EPSD2 resistance across many
// edges, where the contact's history must carry over from triangle to triangle (the mesh
// contact is matched by its normal, sim/forces.cpp mesh_contacts()): a lost history shows as
// a kick in the acceleration of order mu g or mu_r g.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include "grancal/mesh/mesh_query.hpp"
#include "grancal/mesh/motion.hpp"
#include "grancal/mesh/triangle_mesh.hpp"
#include "grancal/sim/step.hpp"
#include "scenes.hpp"

using namespace grancal;
using namespace grancal::verification;

namespace {

constexpr double radius = 5e-3;
constexpr double cell = 2.5e-3;      // grid spacing of the triangulated floor
constexpr double half_width = 60e-3;  // the floor spans [-half_width, half_width]^2

// The floor z = 0 as a grid of cells, each split into two triangles along the diagonal
// (x0, y0)-(x1, y1); corners counter-clockwise seen from above, so every normal is +z.
mesh::TriangleSoup grid_floor() {
  mesh::TriangleSoup soup;
  const int n = static_cast<int>(std::lround(2.0 * half_width / cell));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x0 = -half_width + i * cell, y0 = -half_width + j * cell;
      const double x1 = x0 + cell, y1 = y0 + cell;
      soup.push_back({Vec3{x0, y0, 0.0}, Vec3{x1, y0, 0.0}, Vec3{x1, y1, 0.0}});
      soup.push_back({Vec3{x0, y0, 0.0}, Vec3{x1, y1, 0.0}, Vec3{x0, y1, 0.0}});
    }
  return soup;
}

const std::shared_ptr<const mesh::MeshQuery>& floor_query() {
  static const auto query = std::make_shared<const mesh::MeshQuery>(
      mesh::TriangleMesh::from_soup(grid_floor()), 2.0 * radius);
  return query;
}

enum class Floor { analytic, mesh };

struct Start {
  Vec3 xy;   // horizontal position of the centre
  Vec3 v;    // initial velocity
  Vec3 w;    // initial angular velocity
};

struct Scene {
  Model model;
  State state;
};

// One sphere of `soft()` at its Hertz resting overlap on the floor z = 0, the floor either
// the analytic plane or the triangulated grid, optionally spinning at rpm about +z through
// the origin.
Scene sphere_on_floor(Floor floor, const PairCoefficients& pair, RollingModel rolling, const Start& start,
                      double rpm = 0.0) {
  SceneSpec spec = one_type_scene(soft(), soft_wall(), pair, rolling, {0.0, 0.0, -standard_gravity}, 0.2 * radius);
  const double omega = 2.0 * pi * rpm / 60.0;
  if (floor == Floor::analytic) {
    PlaneWall plane{{0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, 1, {}};
    plane.spin.omega = omega;
    spec.planes.push_back(plane);
  } else {
    const mesh::MeshMotion motion = mesh::rotation_rpm({0.0, 0.0, 0.0}, {0.0, 0.0, 1.0}, rpm);
    spec.meshes.push_back(MeshWall{"floor", floor_query(), std::make_shared<const mesh::MeshMotion>(motion), 1});
  }
  Scene sc{compile_with_recommended_dt(spec, radius, 0.5), State{}};
  const double mass = sphere_mass(soft().density, radius);
  const double delta = hertz_resting_overlap(mass, radius, y_star_of(soft(), soft_wall()), standard_gravity);
  sc.state.particles.add(0, radius, soft().density, {start.xy.x, start.xy.y, radius - delta}, start.v, start.w);
  return sc;
}

struct Worst {
  double force = 0.0, torque = 0.0, wall_force = 0.0, wall_torque = 0.0, wall_axial = 0.0;
};

// Steps both scenes together and records the largest difference of the particle's force and
// torque and of the floor's load, relative to the weight m g (force) and m g times the lever
// arm (torques) or to the value itself where larger.
Worst compare_floors(Scene& analytic, Scene& triangulated, int steps) {
  Worst worst;
  for (int k = 0; k < steps; ++k) {
    step(analytic.model, analytic.state);
    step(triangulated.model, triangulated.state);
    const ParticleStore& a = analytic.state.particles;
    const ParticleStore& m = triangulated.state.particles;
    const double weight = a.mass[0] * standard_gravity;
    const double lever = norm(a.x[0]) + a.radius[0];
    const WallLoad& la = analytic.state.wall_loads.at(0);
    const WallLoad& lm = triangulated.state.wall_loads.at(0);
    worst.force = std::max(worst.force, relative_difference(a.f[0], m.f[0], std::max(weight, norm(a.f[0]))));
    worst.torque = std::max(worst.torque,
                            relative_difference(a.t[0], m.t[0], std::max(weight * a.radius[0], norm(a.t[0]))));
    worst.wall_force = std::max(worst.wall_force, relative_difference(la.force, lm.force, std::max(weight, norm(la.force))));
    worst.wall_torque = std::max(worst.wall_torque,
                                 relative_difference(la.torque, lm.torque, std::max(weight * lever, norm(la.torque))));
    worst.wall_axial = std::max(worst.wall_axial, std::abs(la.axial_torque - lm.axial_torque) / (weight * lever));
  }
  return worst;
}

void expect_same(const Worst& w, const std::string& what) {
  EXPECT_LT(w.force, 1e-9) << what << ": force on the sphere";
  EXPECT_LT(w.torque, 1e-9) << what << ": torque on the sphere";
  EXPECT_LT(w.wall_force, 1e-9) << what << ": force on the floor";
  EXPECT_LT(w.wall_torque, 1e-9) << what << ": torque on the floor about the origin";
  EXPECT_LT(w.wall_axial, 1e-9) << what << ": torque on the floor about its axis z";
}

struct Placement {
  const char* name;
  Vec3 xy;
  Vec3 slide;  // launch velocity of the sliding test
};

// Over a face interior, exactly over an axis-aligned edge (x = 0), exactly over a diagonal
// edge (x = y) and exactly over a vertex (the origin), in the grid cell [0, h]^2. Slid
// obliquely from the first two; along the diagonal x = y from the last two, so that the
// centre stays exactly over diagonal edges and passes exactly over vertices.
const Placement placements[] = {
    {"face", {0.7 * cell, 0.2 * cell, 0.0}, {0.3, 0.07, 0.0}},
    {"axis-aligned edge", {0.0, 0.3 * cell, 0.0}, {0.3, 0.07, 0.0}},
    {"diagonal edge", {0.4 * cell, 0.4 * cell, 0.0}, {0.2, 0.2, 0.0}},
    {"vertex", {0.0, 0.0, 0.0}, {0.2, 0.2, 0.0}},
};

constexpr PairCoefficients sliding_pair{0.5, 0.3, 0.0};

}  // namespace

// Resting on the floor (started at the Hertz overlap, so the normal force is m g at once):
// the mesh contact's overlap and normal are the plane's, F = (k_n delta - gamma_n vn) en.
TEST(MeshFloor, RestingSphereFeelsThePlaneForce) {
  const ScopedThreads one_thread(1);
  for (const Placement& at : placements) {
    Scene a = sphere_on_floor(Floor::analytic, sliding_pair, RollingModel::epsd2, {at.xy, {}, {}});
    Scene m = sphere_on_floor(Floor::mesh, sliding_pair, RollingModel::epsd2, {at.xy, {}, {}});
    const Worst w = compare_floors(a, m, 500);
    expect_same(w, std::string("resting over a ") + at.name);
    EXPECT_EQ(m.state.mesh_contact_count.at(0), 1) << at.name << ": one contact per flat region";
    // and that force is the weight: the plane carries m g (PHYSICS.md normal force at rest, 1e-6)
    const double weight = m.state.particles.mass[0] * standard_gravity;
    EXPECT_NEAR(-m.state.wall_loads[0].force.z, weight, 1e-6 * weight) << at.name;
  }
}

// Sliding (launched at about 0.3 m/s without spin, mu = 0.3): Coulomb sliding, then rolling,
// across several cells.
TEST(MeshFloor, SlidingSphereFeelsThePlaneForce) {
  const ScopedThreads one_thread(1);
  for (const Placement& at : placements) {
    const Vec3 v = at.slide;
    Scene a = sphere_on_floor(Floor::analytic, sliding_pair, RollingModel::epsd2, {at.xy, v, {}});
    Scene m = sphere_on_floor(Floor::mesh, sliding_pair, RollingModel::epsd2, {at.xy, v, {}});
    const Worst w = compare_floors(a, m, 1500);
    expect_same(w, std::string("sliding from a ") + at.name);
    EXPECT_GT(norm(m.state.particles.x[0] - at.xy), 3.0 * cell) << at.name << ": should have crossed several cells";
  }
}

// A sphere at rest on a floor spinning at 30 rpm about z, 12.5 mm off the axis (over a
// vertex at the start, so that it leaves the vertex in a direction the grid does not favour):
// the wall velocity Omega x (p - axis point) drives it (PHYSICS.md vtr for a wall); the mesh
// is queried in its rotating body frame.
TEST(MeshFloor, SpinningFloorDragsLikeTheSpinningPlane) {
  const ScopedThreads one_thread(1);
  const Start start{{5.0 * cell, 0.0, 0.0}, {}, {}};
  Scene a = sphere_on_floor(Floor::analytic, sliding_pair, RollingModel::epsd2, start, 30.0);
  Scene m = sphere_on_floor(Floor::mesh, sliding_pair, RollingModel::epsd2, start, 30.0);
  const Worst w = compare_floors(a, m, 1500);
  expect_same(w, "spinning floor");
  EXPECT_EQ(m.state.mesh_contact_count.at(0), 1) << "one contact on a flat floor";
  EXPECT_GT(norm(m.state.particles.v[0]), 1e-3) << "the floor should have set the sphere moving";
}

// Rolling without slip (v = c w, c = R - delta/2) against EPSD2 resistance (mu_r = 0.1):
// in steady rolling the rolling spring holds |M| = mu_r R F_n and the tangential spring the
// friction force, so the sphere decelerates smoothly at 5 mu_r g / 7. Both springs live in
// the contact history; the per-step acceleration on the mesh must equal the plane's to
// 1e-9 g at every step (a history lost at an edge would kick it by ~mu_r g). Paths: oblique
// (crossing axis-aligned and diagonal edges at generic points) and exactly along the grid
// line y = 0 (centre over edges throughout, over a vertex every cell).
TEST(MeshFloor, RollingAcrossEdgesKeepsSmoothVelocity) {
  const ScopedThreads one_thread(1);
  const PairCoefficients pair{0.5, 0.5, 0.1};
  const double v0 = 0.25;
  const double mass = sphere_mass(soft().density, radius);
  const double c = radius - 0.5 * hertz_resting_overlap(mass, radius, y_star_of(soft(), soft_wall()), standard_gravity);
  const double angle = 20.0 * pi / 180.0;
  const Vec3 oblique{std::cos(angle), std::sin(angle), 0.0}, along_line{1.0, 0.0, 0.0};
  for (const Vec3& dir : {oblique, along_line}) {
    // no slip at the contact point: vtr = v - c w x z = 0 for w = (v0 / c) (z x dir)
    const Vec3 w = cross(Vec3{0.0, 0.0, 1.0}, dir) * (v0 / c);
    const Start start{{-20e-3, 0.0, 0.0}, dir * v0, w};
    Scene a = sphere_on_floor(Floor::analytic, pair, RollingModel::epsd2, start);
    Scene m = sphere_on_floor(Floor::mesh, pair, RollingModel::epsd2, start);
    const int steps = static_cast<int>(0.15 / a.model.dt);
    double worst_kick = 0.0;
    std::set<std::uint32_t> triangles;
    mesh::ContactBuffer contacts;
    for (int k = 0; k < steps; ++k) {
      const Vec3 va = a.state.particles.v[0], vm = m.state.particles.v[0];
      step(a.model, a.state);
      step(m.model, m.state);
      const Vec3 accel_a = (a.state.particles.v[0] - va) / a.model.dt;
      const Vec3 accel_m = (m.state.particles.v[0] - vm) / m.model.dt;
      worst_kick = std::max(worst_kick, norm(accel_m - accel_a));
      floor_query()->find_contacts(m.state.particles.x[0], radius, contacts);
      for (const mesh::MeshContact& hit : contacts) triangles.insert(hit.triangle);
    }
    EXPECT_LT(worst_kick, 1e-9 * standard_gravity) << "largest acceleration difference, mesh vs plane";
    EXPECT_GE(triangles.size(), 10u) << "the path should cross many triangles";
    // still rolling, slowed by 5 mu_r g / 7 (2%: the springs load over the first few ms)
    const ParticleStore& p = m.state.particles;
    const double decel = (v0 - dot(p.v[0], dir)) / m.state.time;
    const double expected = 5.0 * pair.mu_r * standard_gravity / 7.0;
    EXPECT_NEAR(decel, expected, 0.02 * expected);
  }
}
