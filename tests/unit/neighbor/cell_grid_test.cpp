// Cell grid binning: every point sits in the cell that contains it, cells are at least the
// requested size, and the counting sort lists each point exactly once.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "grancal/core/random.hpp"
#include "grancal/neighbor/cell_grid.hpp"

using namespace grancal;

namespace {
std::vector<Vec3> random_points(int n, std::uint64_t seed, double size) {
  Random rng(seed);
  std::vector<Vec3> x;
  for (int i = 0; i < n; ++i) x.push_back({rng.uniform(-size, size), rng.uniform(0.0, size), rng.uniform(0.0, 0.5 * size)});
  return x;
}
}  // namespace

TEST(CellGrid, BinsEveryPointIntoItsCell) {
  const auto x = random_points(500, 1, 0.1);
  CellGrid g;
  g.setup(x, 0.01, 100000);
  EXPECT_GE(g.cell_size(), 0.01);
  EXPECT_GT(g.cells(), 100);
  g.bin(x);
  Vec3 lo = x[0];
  for (const Vec3& p : x) lo = {std::min(lo.x, p.x), std::min(lo.y, p.y), std::min(lo.z, p.z)};
  for (std::size_t i = 0; i < x.size(); ++i) {
    int ix, iy, iz;
    g.coords(g.cell_index()[i], ix, iy, iz);
    EXPECT_EQ(ix, std::min(g.nx() - 1, static_cast<int>((x[i].x - lo.x) / g.cell_size())));
    EXPECT_EQ(iy, std::min(g.ny() - 1, static_cast<int>((x[i].y - lo.y) / g.cell_size())));
    EXPECT_EQ(iz, std::min(g.nz() - 1, static_cast<int>((x[i].z - lo.z) / g.cell_size())));
    EXPECT_EQ(g.cell_of(x[i]), g.cell_index()[i]);
  }
  // counting sort: each cell's range lists exactly its points, each point once
  std::vector<int> seen(x.size(), 0);
  for (int c = 0; c < g.cells(); ++c)
    for (int s = g.start()[c]; s < g.start()[c + 1]; ++s) {
      const int i = g.order()[s];
      ++seen[i];
      EXPECT_EQ(g.cell_index()[i], c);
    }
  EXPECT_TRUE(std::all_of(seen.begin(), seen.end(), [](int k) { return k == 1; }));
  EXPECT_EQ(g.start().back(), 500);
}

TEST(CellGrid, CapsTheCellCount) {
  std::vector<Vec3> x{{0.0, 0.0, 0.0}, {10.0, 10.0, 10.0}};  // sparse: 1e9 cells of 1 cm
  CellGrid g;
  g.setup(x, 0.01, 1000);
  EXPECT_LE(g.cells(), 1000);
  EXPECT_GE(g.cell_size(), 0.01);
  g.bin(x);
  EXPECT_NE(g.cell_index()[0], g.cell_index()[1]);
}

TEST(CellGrid, IndexAndCoordsAreInverse) {
  const auto x = random_points(50, 2, 0.1);
  CellGrid g;
  g.setup(x, 0.02, 100000);
  for (int c = 0; c < g.cells(); ++c) {
    int ix, iy, iz;
    g.coords(c, ix, iy, iz);
    EXPECT_EQ(g.index(ix, iy, iz), c);
  }
}
