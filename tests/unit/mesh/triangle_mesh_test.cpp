#include "grancal/mesh/triangle_mesh.hpp"

#include <gtest/gtest.h>

#include "unit/mesh/mesh_test_util.hpp"

namespace grancal::mesh {
namespace {

TEST(TriangleMesh, WeldsSharedCornersAndBuildsEdges) {
  const TriangleMesh m = TriangleMesh::from_soup(testing::flat_grid(3, 0.5));
  EXPECT_EQ(m.triangle_count(), 18u);
  EXPECT_EQ(m.vertex_count(), 16u);           // (3 + 1)^2
  EXPECT_EQ(m.edge_count(), 3u * 4 * 2 + 9);  // 12 horizontal + 12 vertical + 9 diagonals
  EXPECT_EQ(m.boundary_edge_count(), 12u);
  EXPECT_FALSE(m.is_closed());
  EXPECT_TRUE(m.is_consistently_oriented());
  // Edge adjacency: an interior edge joins two triangles that both list it.
  for (std::size_t t = 0; t < m.triangle_count(); ++t)
    for (int k = 0; k < 3; ++k) {
      const Edge& e = m.edge(m.triangle_edges(t)[k]);
      EXPECT_TRUE(e.triangles[0] == t || e.triangles[1] == t);
      const std::uint32_t a = m.triangles()[t][k], b = m.triangles()[t][(k + 1) % 3];
      EXPECT_EQ(e.vertices[0], std::min(a, b));
      EXPECT_EQ(e.vertices[1], std::max(a, b));
    }
  const Aabb box = m.bounding_box();
  EXPECT_EQ(box.lo, (Vec3{0, 0, 0}));
  EXPECT_EQ(box.hi, (Vec3{1.5, 1.5, 0}));
}

TEST(TriangleMesh, WeldsWithinTolerance) {
  TriangleSoup soup{{Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0, 1, 0}}, {Vec3{1, 0, 1e-12}, Vec3{1, 1, 0}, Vec3{0, 1, 0}}};
  EXPECT_EQ(TriangleMesh::from_soup(soup).vertex_count(), 4u);  // 1e-12 < 1e-9 * diagonal
  MeshBuildOptions exact;
  exact.weld_relative_tolerance = 0.0;
  EXPECT_EQ(TriangleMesh::from_soup(soup, exact).vertex_count(), 5u);
}

TEST(TriangleMesh, ClosedBoxIsClosedOpenBoxIsNot) {
  const TriangleMesh closed = TriangleMesh::from_soup(testing::box_soup({0, 0, 0}, {1, 2, 3}));
  EXPECT_EQ(closed.triangle_count(), 12u);
  EXPECT_EQ(closed.vertex_count(), 8u);
  EXPECT_TRUE(closed.is_closed());
  EXPECT_TRUE(closed.is_consistently_oriented());
  EXPECT_EQ(closed.boundary_edge_count(), 0u);

  const TriangleMesh open = TriangleMesh::from_soup(testing::box_soup({0, 0, 0}, {1, 2, 3}, true));
  EXPECT_FALSE(open.is_closed());
  EXPECT_EQ(open.boundary_edge_count(), 4u);  // the rim of the missing top
}

TEST(TriangleMesh, FlippedTriangleIsNotConsistentlyOriented) {
  TriangleSoup soup = testing::box_soup({0, 0, 0}, {1, 1, 1});
  std::swap(soup[3][1], soup[3][2]);
  const TriangleMesh m = TriangleMesh::from_soup(soup);
  EXPECT_TRUE(m.is_closed());
  EXPECT_FALSE(m.is_consistently_oriented());
}

TEST(TriangleMesh, NonManifoldEdgeIsCountedAndNotClosed) {
  TriangleSoup soup = testing::box_soup({0, 0, 0}, {1, 1, 1});
  soup.push_back({Vec3{0, 0, 0}, Vec3{1, 0, 0}, Vec3{0.5, -1, 0.5}});  // a fin on the edge (0,0,0)-(1,0,0)
  const TriangleMesh m = TriangleMesh::from_soup(soup);
  EXPECT_EQ(m.non_manifold_edge_count(), 1u);
  EXPECT_FALSE(m.is_closed());
}

TEST(TriangleMesh, NormalAndAreaFollowVertexOrder) {
  const TriangleMesh m = TriangleMesh::from_soup(TriangleSoup{{Vec3{0, 0, 0}, Vec3{2, 0, 0}, Vec3{0, 3, 0}}});
  EXPECT_EQ(m.unit_normal(0), (Vec3{0, 0, 1}));
  EXPECT_DOUBLE_EQ(m.area(0), 3.0);  // |ab x ac| / 2
}

TEST(TriangleMesh, EmptyMeshIsNotClosed) {
  const TriangleMesh m = TriangleMesh::from_soup(TriangleSoup{});
  EXPECT_TRUE(m.empty());
  EXPECT_FALSE(m.is_closed());
}

}  // namespace
}  // namespace grancal::mesh
