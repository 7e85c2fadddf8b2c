// The warning of a bed sliding on a faceted mesh drum: only for mesh walls with kinks, only
// from facet_grip_wall_slip on, and it names the facet angle and where the measurement is.
#include "grancal/drum/facet_warning.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "drum_test_util.hpp"
#include "grancal/mesh/drum_mesh.hpp"
#include "grancal/mesh/stl.hpp"

namespace grancal::drum {
namespace {

using testing::small_setup;
using testing::TempDir;

// The small test drum with mesh walls of `segments` segments; `rotates` for its side.
DrumSetup mesh_setup(const TempDir& dir, int segments, bool rotates) {
  mesh::DrumSpec d;
  d.diameter = 0.024;
  d.depth = 0.012;
  d.segments = segments;
  mesh::write_stl(dir.path() / "drum.stl", mesh::make_drum(d, false).shell, mesh::StlFormat::binary);
  std::string text = testing::small_case;
  const std::string depth = "depth_m = 0.012\n";
  text.replace(text.find(depth), depth.size(),
               depth + "walls = \"mesh\"\n[[drum.mesh]]\nfile = \"drum.stl\"\nrotates_with_drum = " + (rotates ? "true" : "false") + "\n");
  return small_setup({}, text, (dir.path() / "mesh.toml").string());
}

TEST(FacetWarning, SlidingBedOnAFacetedDrumIsWarnedWithTheFacetAngle) {
  TempDir dir("facet-warn");
  const DrumSetup s = mesh_setup(dir, 36, true);
  EXPECT_NEAR(s.wall_facet_deg, 10.0, 1e-4);  // float32 STL
  const auto w = facet_grip_warning(s, 0.83);
  ASSERT_TRUE(w.has_value());
  EXPECT_NE(w->find("wall slip 0.83"), std::string::npos) << *w;
  EXPECT_NE(w->find("(10 deg, about 36 segments)"), std::string::npos) << *w;
  EXPECT_NE(w->find("walls = \"analytic\""), std::string::npos) << *w;
  EXPECT_NE(w->find("docs/VALIDATION.md"), std::string::npos) << *w;
  EXPECT_NE(w->find("docs/CASE_FILE.md"), std::string::npos) << *w;
  EXPECT_TRUE(facet_grip_warning(s, facet_grip_wall_slip).has_value());  // from the threshold on
}

TEST(FacetWarning, NoneForABedCarriedByTheWall) {
  TempDir dir("facet-carried");
  const DrumSetup s = mesh_setup(dir, 72, true);
  EXPECT_FALSE(facet_grip_warning(s, 0.11).has_value());  // a cascading bed
  EXPECT_FALSE(facet_grip_warning(s, std::nextafter(facet_grip_wall_slip, 0.0)).has_value());
  EXPECT_FALSE(facet_grip_warning(s, NAN).has_value());  // unknown drum speed
}

TEST(FacetWarning, NoneForSmoothWalls) {
  EXPECT_FALSE(facet_grip_warning(small_setup(), 1.0).has_value());  // the analytic cylinder
  TempDir dir("facet-static");
  EXPECT_FALSE(facet_grip_warning(mesh_setup(dir, 36, false), 1.0).has_value());  // no turning mesh
}

}  // namespace
}  // namespace grancal::drum
