#pragma once
// paraview.py of a run folder: a ParaView Python script (paraview --script=paraview.py, or
// View > Python Shell > Run Script) that opens the run's particle and wall collections
// (vtk/particles.pvd, vtk/walls.pvd), draws the particles as spheres of their radius
// coloured by speed, clips the walls by the plane through the drum centre normal to the axis
// so that the bed shows through the cut-away front half, and looks along the axis as
// snapshot.png does.
#include <filesystem>
#include <string>

#include "grancal/core/vec3.hpp"

namespace grancal::drum {

struct ParaviewView {
  Vec3 center, axis, up;  // drum centre (m), unit axis, unit up (-gravity across the axis)
  double radius = 0;      // drum radius (m)
};

std::string paraview_script(const ParaviewView& view);
void write_paraview_script(const std::filesystem::path& run_dir, const ParaviewView& view);

}  // namespace grancal::drum
