#include "grancal/mesh/facet_kinks.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "grancal/core/constants.hpp"
#include "grancal/core/error.hpp"
#include "grancal/mesh/drum_mesh.hpp"

namespace grancal::mesh {
namespace {

TriangleMesh drum(int segments, Axis axis, bool open_front) {
  DrumSpec s;
  s.diameter = 0.048;
  s.depth = 0.025;
  s.axis = axis;
  s.segments = segments;
  return TriangleMesh::from_soup(make_drum(s, open_front).shell);
}

// A regular N-gon: neighbouring side facets meet at 360/N deg, one kink per axial edge
// between two segments (N per axial ring); the discs and the diagonals inside a facet are
// not side kinks.
TEST(FacetKinks, RegularDrumKinksAreThreeHundredSixtyOverN) {
  for (int n : {36, 72, 144, 360}) {
    DrumSpec s;
    s.diameter = 0.048;
    s.depth = 0.025;
    s.segments = n;
    s.axial_divisions = 3;
    const TriangleMesh m = TriangleMesh::from_soup(make_drum(s, true).shell);
    const FacetKinks k = side_facet_kinks(m, {0.0, 1.0, 0.0});
    EXPECT_EQ(k.count, static_cast<std::size_t>(3 * n)) << n;
    EXPECT_NEAR(k.median_deg, 360.0 / n, 1e-9) << n;
    EXPECT_NEAR(k.max_deg, 360.0 / n, 1e-9) << n;
  }
}

TEST(FacetKinks, AxisOfAnyLengthAndDirection) {
  const FacetKinks k = side_facet_kinks(drum(72, Axis::x, false), {-3.0, 0.0, 0.0});
  EXPECT_NEAR(k.median_deg, 5.0, 1e-9);
}

// Seen along another axis, the drum's side facets are not side facets: its discs are, and
// a flat disc has no kinks.
TEST(FacetKinks, FlatSurfaceHasNone) {
  DrumSpec s;
  s.diameter = 0.048;
  s.depth = 0.025;
  const TriangleMesh disc = TriangleMesh::from_soup(drum_disc(s, true));
  const FacetKinks k = side_facet_kinks(disc, {1.0, 0.0, 0.0});
  EXPECT_EQ(k.count, 0u);
  EXPECT_TRUE(std::isnan(k.median_deg));
  EXPECT_TRUE(std::isnan(k.max_deg));
}

// One lifter-like 90-degree step among 5-degree kinks: the median stays the drum's facet
// angle, the maximum shows the step.
TEST(FacetKinks, MedianAndMaximumOfUnequalKinks) {
  const Vec3 y{0.0, 1.0, 0.0};
  TriangleSoup soup;
  // a strip of quads (two triangles each) in the x-z plane's profile, extruded along y;
  // profile corners turn by 5, 5, 90 deg
  const double deg = pi / 180.0;
  std::vector<Vec3> profile{{0, 0, 0}};
  double heading = 0.0;
  for (double turn : {0.0, 5.0, 5.0, 90.0}) {
    heading += turn * deg;
    profile.push_back(profile.back() + Vec3{std::cos(heading), 0.0, std::sin(heading)} * 0.01);
  }
  for (std::size_t i = 0; i + 1 < profile.size(); ++i) {
    const Vec3 a = profile[i], b = profile[i + 1], c = a + y * 0.01, d = b + y * 0.01;
    soup.push_back({a, b, d});
    soup.push_back({a, d, c});
  }
  const FacetKinks k = side_facet_kinks(TriangleMesh::from_soup(soup), y);
  EXPECT_EQ(k.count, 3u);
  EXPECT_NEAR(k.median_deg, 5.0, 1e-9);
  EXPECT_NEAR(k.max_deg, 90.0, 1e-9);
}

TEST(FacetKinks, ZeroAxisIsRefused) {
  EXPECT_THROW(side_facet_kinks(drum(12, Axis::y, false), {0.0, 0.0, 0.0}), ParameterError);
}

}  // namespace
}  // namespace grancal::mesh
