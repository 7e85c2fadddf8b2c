// Structure-of-arrays particle store: stable ids across insertion, permutation and removal.
#include <gtest/gtest.h>

#include <cmath>

#include "grancal/core/constants.hpp"
#include "grancal/particles/particle_store.hpp"

using namespace grancal;

namespace {

// Five particles; particle k has radius (k+1) mm and x = k.
ParticleStore five() {
  ParticleStore p;
  for (int k = 0; k < 5; ++k)
    p.add(k % 2, (k + 1) * 1e-3, 1000.0, {double(k), 0.0, 0.0}, {0.0, double(k), 0.0}, {0.0, 0.0, double(k)});
  return p;
}

void expect_consistent(const ParticleStore& p) {
  const std::size_t n = p.id.size();
  for (std::size_t s : {p.type.size(), p.radius.size(), p.mass.size(), p.inv_mass.size(), p.inv_inertia.size(),
                        p.x.size(), p.v.size(), p.w.size(), p.f.size(), p.t.size()})
    EXPECT_EQ(s, n);
}

// The particle's data still belongs to its id: x = v.y = w.z = id, radius (id+1) mm.
void expect_belongs(const ParticleStore& p, int slot) {
  const auto k = static_cast<double>(p.id[slot]);
  EXPECT_EQ(p.x[slot].x, k);
  EXPECT_EQ(p.v[slot].y, k);
  EXPECT_EQ(p.w[slot].z, k);
  EXPECT_DOUBLE_EQ(p.radius[slot], (k + 1) * 1e-3);
  EXPECT_EQ(p.type[slot], static_cast<int>(p.id[slot] % 2));
}

}  // namespace

// m = rho (4/3) pi R^3, I = (2/5) m R^2
TEST(ParticleStore, AddComputesMassAndInertia) {
  ParticleStore p;
  const ParticleId a = p.add(0, 2e-3, 1500.0, {1.0, 2.0, 3.0});
  const double m = 1500.0 * 4.0 / 3.0 * pi * 8e-9;
  EXPECT_EQ(a, 0);
  EXPECT_NEAR(p.mass[0], m, 1e-15 * m);
  EXPECT_NEAR(p.inv_mass[0], 1.0 / m, 1e-12 / m);
  EXPECT_NEAR(p.inv_inertia[0], 1.0 / (0.4 * m * 4e-6), 1e-9 / (0.4 * m * 4e-6));
  EXPECT_EQ(p.x[0], (Vec3{1.0, 2.0, 3.0}));
  EXPECT_EQ(p.v[0], Vec3{});
  expect_consistent(p);
}

TEST(ParticleStore, IdsAreSequentialAndUnique) {
  ParticleStore p = five();
  for (int k = 0; k < 5; ++k) EXPECT_EQ(p.id[k], k);
  EXPECT_EQ(p.next_id(), 5);
  p.add_with_id(42, 0, 1e-3, 1000.0, {}, {}, {});
  EXPECT_EQ(p.next_id(), 43) << "explicit ids move the counter past them";
  EXPECT_EQ(p.add(0, 1e-3, 1000.0, {}), 43);
}

// new slot k holds old slot order[k]
TEST(ParticleStore, PermuteMovesEveryArray) {
  ParticleStore p = five();
  p.f[3] = {7.0, 0.0, 0.0};
  p.t[3] = {0.0, 8.0, 0.0};
  p.permute({3, 0, 4, 1, 2});
  expect_consistent(p);
  const ParticleId expected[] = {3, 0, 4, 1, 2};
  for (int k = 0; k < 5; ++k) {
    EXPECT_EQ(p.id[k], expected[k]);
    expect_belongs(p, k);
  }
  EXPECT_EQ(p.f[0].x, 7.0);
  EXPECT_EQ(p.t[0].y, 8.0);
}

TEST(ParticleStore, RemoveFlaggedKeepsOrderAndIds) {
  ParticleStore p = five();
  EXPECT_EQ(p.remove_flagged({0, 1, 0, 1, 0}), 2);
  ASSERT_EQ(p.size(), 3);
  expect_consistent(p);
  const ParticleId expected[] = {0, 2, 4};
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(p.id[k], expected[k]);
    expect_belongs(p, k);
  }
  EXPECT_EQ(p.add(0, 1e-3, 1000.0, {}), 5) << "removed ids are never reused";
  EXPECT_EQ(p.remove_flagged({0, 0, 0, 0}), 0);
  EXPECT_EQ(p.size(), 4);
  EXPECT_EQ(p.remove_flagged({1, 1, 1, 1}), 4);
  EXPECT_TRUE(p.empty());
}

TEST(ParticleStore, PermuteArrayHelper) {
  std::vector<int> a{10, 11, 12}, scratch;
  permute_array(a, {2, 2, 0}, scratch);
  EXPECT_EQ(a, (std::vector<int>{12, 12, 10}));
}
