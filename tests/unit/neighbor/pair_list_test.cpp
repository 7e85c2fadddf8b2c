// Verlet pair list: exactly the pairs closer than R_i + R_j + skin (against brute force), each
// once and owned by the smaller stable id; contact histories carried across a rebuild in
// which the arrays were re-sorted.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <numeric>
#include <set>
#include <utility>

#include "grancal/core/random.hpp"
#include "grancal/neighbor/pair_list.hpp"

using namespace grancal;

namespace {

using IdPair = std::pair<ParticleId, ParticleId>;

constexpr double skin = 0.3e-3;

ParticleStore random_particles(int n, std::uint64_t seed) {
  Random rng(seed);
  ParticleStore p;
  for (int i = 0; i < n; ++i)
    p.add(0, rng.uniform(0.5e-3, 1.5e-3), 1000.0, {rng.uniform(0.0, 0.02), rng.uniform(0.0, 0.02), rng.uniform(0.0, 0.01)});
  return p;
}

void build(const ParticleStore& p, const HistoryCarry& carry, const std::vector<int>& old_slot, PairList& list) {
  double r_max = 0.0;
  for (double r : p.radius) r_max = std::max(r_max, r);
  CellGrid grid;
  grid.setup(p.x, 2.0 * r_max + skin, 8L * p.size() + 1000L);
  grid.bin(p.x);
  build_pair_list(p, grid, skin, carry, old_slot, list);
}

std::set<IdPair> brute_force(const ParticleStore& p) {
  std::set<IdPair> pairs;
  for (int i = 0; i < p.size(); ++i)
    for (int j = i + 1; j < p.size(); ++j) {
      const double cut = p.radius[i] + p.radius[j] + skin;
      if (norm2(p.x[i] - p.x[j]) < cut * cut) pairs.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  return pairs;
}

// A history value that names its pair, so that a mix-up cannot go unseen.
PairHistory history_of(const IdPair& ids) {
  const auto a = static_cast<double>(ids.first), b = static_cast<double>(ids.second);
  return {{a, b, 1.0}, {b, a, 2.0}};
}

}  // namespace

TEST(PairList, ContainsExactlyThePairsWithinCutoff) {
  const ParticleStore p = random_particles(800, 3);
  PairList list;
  build(p, HistoryCarry{}, {}, list);
  std::set<IdPair> listed;
  for (int i = 0; i < list.owners(); ++i)
    for (int k = list.offset[i]; k < list.offset[i + 1]; ++k) {
      const int j = list.partner[k];
      EXPECT_LT(p.id[i], p.id[j]) << "owned by the smaller id";
      EXPECT_TRUE(listed.insert({p.id[i], p.id[j]}).second) << "listed twice";
      EXPECT_EQ(list.touching[k], 0) << "no history yet";
    }
  const std::set<IdPair> expected = brute_force(p);
  EXPECT_GT(expected.size(), 500u) << "the test scene should be dense enough";
  EXPECT_EQ(listed, expected);
  EXPECT_EQ(list.entries(), static_cast<int>(expected.size()));
  EXPECT_EQ(list.contacts(), 0);
}

TEST(PairList, HistoryCarriedAcrossRebuildWithResorting) {
  ParticleStore p = random_particles(600, 4);
  PairList list;
  build(p, HistoryCarry{}, {}, list);
  // mark the overlapping pairs as touching, with a history naming the pair
  std::map<IdPair, PairHistory> touching;
  for (int i = 0; i < list.owners(); ++i)
    for (int k = list.offset[i]; k < list.offset[i + 1]; ++k) {
      const int j = list.partner[k];
      if (norm(p.x[i] - p.x[j]) < p.radius[i] + p.radius[j]) {
        const IdPair ids{p.id[i], p.id[j]};
        list.touching[k] = 1;
        list.history[k] = history_of(ids);
        touching[ids] = list.history[k];
      }
    }
  ASSERT_GT(touching.size(), 50u);
  EXPECT_EQ(list.contacts(), static_cast<int>(touching.size()));
  HistoryCarry carry;
  carry.collect(list, p.id);
  EXPECT_EQ(carry.size(), static_cast<int>(touching.size()));

  // re-sort: a random permutation (new slot k holds old slot order[k])
  std::vector<int> order(static_cast<std::size_t>(p.size()));
  std::iota(order.begin(), order.end(), 0);
  Random rng(5);
  std::shuffle(order.begin(), order.end(), rng.engine());
  p.permute(order);
  PairList rebuilt;
  build(p, carry, order, rebuilt);

  int carried = 0;
  for (int i = 0; i < rebuilt.owners(); ++i)
    for (int k = rebuilt.offset[i]; k < rebuilt.offset[i + 1]; ++k) {
      const IdPair ids{p.id[i], p.id[rebuilt.partner[k]]};
      const auto it = touching.find(ids);
      if (it == touching.end()) {
        EXPECT_EQ(rebuilt.touching[k], 0);
        EXPECT_EQ(rebuilt.history[k].shear, Vec3{});
        continue;
      }
      ++carried;
      EXPECT_EQ(rebuilt.touching[k], 1);
      EXPECT_EQ(rebuilt.history[k].shear, it->second.shear);
      EXPECT_EQ(rebuilt.history[k].roll, it->second.roll);
    }
  EXPECT_EQ(carried, static_cast<int>(touching.size())) << "every touching pair keeps its history";
}

// A particle added since the collect (old slot -1) starts without history.
TEST(PairList, NewParticlesStartWithoutHistory) {
  HistoryCarry carry;
  PairHistory h{};
  EXPECT_FALSE(carry.find(-1, 3, h));
  EXPECT_FALSE(carry.find(7, 3, h));
}
