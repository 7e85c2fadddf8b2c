#include "grancal/drum/paraview_script.hpp"

#include <gtest/gtest.h>

namespace grancal::drum {
namespace {

// The script names the run's collections, scales unit glyph spheres (radius 0.5) by 2 r,
// colours by |velocity|, clips the walls through the centre normal to the axis, and puts the
// camera 4.5 R from the centre on the -axis side (the view of snapshot.png).
TEST(ParaviewScript, OpensTheRunAsDescribed) {
  const std::string s = paraview_script({{0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {0.0, 0.0, 1.0}, 0.02});
  for (const char* part : {"\"particles.pvd\"", "\"walls.pvd\"", "ScaleArray = [\"POINTS\", \"radius\"]", "ScaleFactor = 2.0",
                           "mag(velocity)", "ClipType = \"Plane\"", "cut.ClipType.Normal = axis", "from paraview.simple import *"})
    EXPECT_NE(s.find(part), std::string::npos) << part;
  EXPECT_NE(s.find("view.CameraPosition = [0, -0.09, 0]"), std::string::npos) << s;
  EXPECT_NE(s.find("view_up = [0, 0, 1]"), std::string::npos);
}

}  // namespace
}  // namespace grancal::drum
