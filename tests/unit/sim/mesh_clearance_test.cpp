// The mesh clearance cache (sim/forces.cpp, MeshClearance): a particle is skipped only while
// it cannot touch a mesh, so a run with the cache is bitwise the run without it; and the
// cache is used (most particles of a bed skip most steps). Also MeshQuery::distance_within
// against the distance to every triangle.
#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <random>

#include "grancal/mesh/closest_point.hpp"
#include "grancal/mesh/drum_mesh.hpp"
#include "grancal/mesh/mesh_query.hpp"
#include "grancal/mesh/motion.hpp"
#include "grancal/mesh/triangle_mesh.hpp"
#include "grancal/sim/step.hpp"

using namespace grancal;

namespace {

constexpr double drum_r = 0.008, depth = 0.006, r = 0.0004;

mesh::TriangleMesh drum_shell() {
  mesh::DrumSpec ds;
  ds.diameter = 2.0 * drum_r;
  ds.depth = depth;
  ds.axis = mesh::Axis::y;
  ds.segments = 24;  // coarse: facet kinks and corners are met as well as faces
  return mesh::TriangleMesh::from_soup(mesh::make_drum(ds, false).shell);
}

// A closed drum turning fast (300 rpm, its rim at 0.25 m/s) about y, with a loose cloud of
// 0.4 mm spheres flying at up to 0.5 m/s and falling in it: for 30 ms, in which they reach
// the walls and collide.
Model drum_model(bool clearance) {
  SceneSpec s;
  s.materials = {{"grain", 1570.0, 5e7, 0.25, false}, {"wall", 0.0, 5e7, 0.25, true}};
  s.pairs = {{0, 0, {0.3, 0.5, 0.3}}, {0, 1, {0.3, 0.5, 0.0}}};
  s.law.rolling = RollingModel::epsd2;
  s.dt = 2e-6;
  s.neighbor.skin = 0.2 * r;
  s.neighbor.mesh_clearance = clearance;
  auto query = std::make_shared<const mesh::MeshQuery>(drum_shell(), 2.0 * r);
  s.meshes.push_back(MeshWall{"drum", query,
                              std::make_shared<const mesh::MeshMotion>(mesh::rotation_rpm({}, {0.0, 1.0, 0.0}, 300.0)), 1});
  return compile_model(s);
}

State loose_bed() {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  State s;
  const double a = 2.2 * r;
  for (int ix = -8; ix <= 8; ++ix)
    for (int iy = -2; iy <= 2; ++iy)
      for (int iz = -8; iz <= 8; ++iz) {
        const Vec3 c{ix * a + u(rng) * 0.05 * r, iy * a, iz * a + u(rng) * 0.05 * r};
        if (std::hypot(c.x, c.z) > 0.95 * drum_r - r || std::abs(c.y) > 0.5 * depth - 1.2 * r) continue;
        s.particles.add(0, r, 1570.0, c, {u(rng) * 0.3, u(rng) * 0.3, u(rng) * 0.3});
      }
  return s;
}

TEST(MeshClearance, RunIsBitwiseTheRunWithoutIt) {
  const Model with = drum_model(true), without = drum_model(false);
  State a = loose_bed(), b = loose_bed();
  ASSERT_GT(a.particles.size(), 300);
  std::int64_t skipped_steps = 0, contacts = 0;
  for (int k = 0; k < 15000; ++k) {
    step(with, a);
    step(without, b);
    if (k % 100 == 0)
      for (int i = 0; i < a.particles.size(); ++i) {
        const MeshClearance& c = a.mesh_clearance[static_cast<std::size_t>(i)];
        skipped_steps += c.gap > 0.0 && c.time < a.time - 0.5 * with.dt;  // found earlier, still in use
        contacts += a.mesh_contact_count[static_cast<std::size_t>(i)];
      }
  }
  ASSERT_EQ(a.particles.size(), b.particles.size());
  for (int i = 0; i < a.particles.size(); ++i) {
    ASSERT_EQ(a.particles.id[i], b.particles.id[i]);
    EXPECT_EQ(a.particles.x[i], b.particles.x[i]) << "particle " << i;
    EXPECT_EQ(a.particles.v[i], b.particles.v[i]) << "particle " << i;
    EXPECT_EQ(a.particles.w[i], b.particles.w[i]) << "particle " << i;
  }
  for (std::size_t w = 0; w < a.wall_loads.size(); ++w) EXPECT_EQ(a.wall_loads[w].force, b.wall_loads[w].force);
  // the bed reached the walls (the comparison covers contacts), and the cache was used
  EXPECT_GT(contacts, 1000);
  EXPECT_GT(skipped_steps, 150 * a.particles.size() / 4);
}

TEST(MeshClearance, DistanceWithinIsTheDistanceToTheNearestTriangle) {
  const mesh::TriangleMesh m = drum_shell();
  const mesh::MeshQuery q(m, 2.0 * r);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int near = 0;
  for (int k = 0; k < 2000; ++k) {
    const Vec3 c{u(rng) * 1.1 * drum_r, u(rng) * 0.6 * depth, u(rng) * 1.1 * drum_r};
    const double reach = 3.0 * r;
    double exact = 1e300;
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const auto v = m.triangle_vertices(t);
      exact = std::min(exact, norm(c - mesh::closest_point_on_triangle(c, v[0], v[1], v[2]).point));
    }
    const double got = q.distance_within(c, reach);
    if (exact < reach) {
      ++near;
      EXPECT_NEAR(got, exact, 1e-15) << k;
    } else {
      EXPECT_EQ(got, reach) << k;
    }
  }
  EXPECT_GT(near, 100);
  // the farthest vertex of the drum from its axis: a polygon corner, at R
  EXPECT_NEAR(q.max_distance_from_line({}, {0.0, 1.0, 0.0}), drum_r, 1e-15);
}

}  // namespace
