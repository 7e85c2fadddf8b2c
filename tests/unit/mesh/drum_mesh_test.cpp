#include "grancal/mesh/drum_mesh.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/mesh/stl.hpp"
#include "unit/mesh/mesh_test_util.hpp"

namespace grancal::mesh {
namespace {

DrumSpec thesis_drum() {
  DrumSpec s;
  s.diameter = 0.048;
  s.depth = 0.025;
  s.axis = Axis::y;
  return s;
}

TEST(DrumMesh, DefaultSegmentsKeepInscribedRadiusWithinAThousandth) {
  const int n = default_drum_segments();
  EXPECT_EQ(n, 72);
  EXPECT_GE(std::cos(pi / n), 0.999);       // inscribed radius R cos(pi/N) >= 0.999 R
  EXPECT_LT(std::cos(pi / (n - 4)), 0.999);  // and the next smaller multiple of 4 fails
}

TEST(DrumMesh, ClosedDrumIsClosedAndConsistentlyOriented) {
  const DrumMeshes d = make_drum(thesis_drum(), false);
  EXPECT_TRUE(d.front.empty());
  const TriangleMesh m = TriangleMesh::from_soup(d.shell);
  EXPECT_EQ(m.degenerate_dropped(), 0u);
  EXPECT_TRUE(m.is_closed());
  EXPECT_TRUE(m.is_consistently_oriented());
  const Aabb box = m.bounding_box();
  EXPECT_NEAR(box.lo.y, -0.0125, 1e-15);
  EXPECT_NEAR(box.hi.y, 0.0125, 1e-15);
  EXPECT_NEAR(box.hi.x, 0.024, 1e-15);
  EXPECT_NEAR(box.lo.z, -0.024, 1e-15);
}

TEST(DrumMesh, ClosedWithoutWeldingBecauseRimPointsAreIdentical) {
  MeshBuildOptions exact;
  exact.weld_relative_tolerance = 0.0;
  DrumSpec s = thesis_drum();
  s.axis = Axis::x;
  s.segments = 30;
  EXPECT_TRUE(TriangleMesh::from_soup(make_drum(s, false).shell, exact).is_closed());
}

TEST(DrumMesh, NormalsPointIntoTheDrum) {
  for (Axis axis : {Axis::x, Axis::y, Axis::z}) {
    DrumSpec s = thesis_drum();
    s.axis = axis;
    const TriangleMesh m = TriangleMesh::from_soup(make_drum(s, false).shell);
    double volume6 = 0.0;  // divergence theorem: sum a . (b x c) = -6 V for inward normals
    for (std::size_t t = 0; t < m.triangle_count(); ++t) {
      const TriangleVertices v = m.triangle_vertices(t);
      const Vec3 centroid = (v[0] + v[1] + v[2]) / 3.0;
      const Vec3 n = m.unit_normal(t);
      // Inward: moving along the normal from the centroid goes towards the drum's centre
      // region (dot with the centroid's position is negative).
      EXPECT_LT(dot(n, centroid), 0.0);
      volume6 += dot(v[0], cross(v[1], v[2]));
    }
    // Polygonal prism volume: (N/2) R^2 sin(2 pi / N) L
    const double R = 0.024, L = 0.025;
    const int N = default_drum_segments();
    EXPECT_NEAR(-volume6 / 6.0, 0.5 * N * R * R * std::sin(2.0 * pi / N) * L, 1e-15);
  }
}

TEST(DrumMesh, OpenFrontSplitsTheFrontPlate) {
  const DrumMeshes d = make_drum(thesis_drum(), true);
  const TriangleMesh shell = TriangleMesh::from_soup(d.shell);
  const TriangleMesh front = TriangleMesh::from_soup(d.front);
  EXPECT_FALSE(shell.is_closed());
  EXPECT_EQ(shell.boundary_edge_count(), 72u);  // the open front rim
  EXPECT_FALSE(front.is_closed());
  EXPECT_EQ(front.boundary_edge_count(), 72u);
  for (const Vec3& v : front.vertices()) EXPECT_EQ(v.y, -0.0125);
  for (std::size_t t = 0; t < front.triangle_count(); ++t) EXPECT_NEAR(front.unit_normal(t).y, 1.0, 1e-12);
  // Together they close the drum.
  TriangleSoup both = d.shell;
  both.insert(both.end(), d.front.begin(), d.front.end());
  EXPECT_TRUE(TriangleMesh::from_soup(both).is_closed());
}

TEST(DrumMesh, CornersLieOnTheCircle) {
  DrumSpec s = thesis_drum();
  s.axis = Axis::z;
  s.segments = 16;
  for (const TriangleVertices& t : drum_side(s))
    for (const Vec3& v : t) EXPECT_NEAR(std::hypot(v.x, v.y), 0.024, 1e-15);
}

TEST(DrumMesh, StlFileRoundTripStaysClosed) {
  testing::ScratchDir dir("drum");
  write_stl(dir / "drum.stl", make_drum(thesis_drum(), false).shell, StlFormat::binary);
  EXPECT_TRUE(read_stl(dir / "drum.stl").is_closed());
}

TEST(DrumMesh, InvalidSpecIsAnError) {
  DrumSpec s = thesis_drum();
  s.diameter = -1.0;
  EXPECT_THROW(make_drum(s, false), ParameterError);
  s = thesis_drum();
  s.segments = 2;
  EXPECT_THROW(make_drum(s, false), ParameterError);
}

}  // namespace
}  // namespace grancal::mesh
