#include "grancal/drum/paraview_script.hpp"

#include <fmt/format.h>

#include "grancal/core/atomic_file.hpp"

namespace grancal::drum {

namespace {
std::string triple(const Vec3& v) { return fmt::format("[{:.9g}, {:.9g}, {:.9g}]", v.x, v.y, v.z); }
}  // namespace

std::string paraview_script(const ParaviewView& v) {
  const Vec3 camera = v.center - v.axis * (4.5 * v.radius);  // the -axis side, as snapshot.png
  return fmt::format(R"py(# ParaView script of this grancal run folder (written by grancal; rewrite it with
# `grancal paraview DIR`). Open with:  paraview --script=paraview.py
# or in ParaView: View > Python Shell > Run Script. Particles are spheres of their radius
# coloured by speed; the walls are clipped by the plane through the drum centre normal to
# its axis, so the front half is cut away and the bed shows through.
import os
from paraview.simple import *

here = os.path.dirname(os.path.abspath(__file__))
center = {center}
axis = {axis}
view_up = {up}

particles = PVDReader(registrationName="particles", FileName=os.path.join(here, "vtk", "particles.pvd"))
speed = Calculator(registrationName="speed", Input=particles)
speed.ResultArrayName = "speed"
speed.Function = "mag(velocity)"
spheres = Glyph(registrationName="spheres", Input=speed, GlyphType="Sphere")
spheres.OrientationArray = ["POINTS", "No orientation array"]
spheres.ScaleArray = ["POINTS", "radius"]
spheres.ScaleFactor = 2.0  # the glyph sphere has radius 0.5: scaled by 2 r it has radius r
spheres.GlyphMode = "All Points"
spheres.GlyphType.ThetaResolution = 12
spheres.GlyphType.PhiResolution = 8

view = GetActiveViewOrCreate("RenderView")
shown = Show(spheres, view)
ColorBy(shown, ("POINTS", "speed"))
shown.SetScalarBarVisibility(view, True)

walls_file = os.path.join(here, "vtk", "walls.pvd")
if os.path.exists(walls_file):
    walls = PVDReader(registrationName="walls", FileName=walls_file)
    cut = Clip(registrationName="walls cut open", Input=walls)
    cut.ClipType = "Plane"
    cut.ClipType.Origin = center
    cut.ClipType.Normal = axis  # keeps the half on the +axis side, away from the camera
    cut.Invert = 0
    wall_display = Show(cut, view)
    wall_display.ColorArrayName = ["POINTS", ""]  # a plain colour, no array
    wall_display.DiffuseColor = [0.75, 0.75, 0.78]
    wall_display.Opacity = 0.6

view.CameraPosition = {camera}
view.CameraFocalPoint = center
view.CameraViewUp = view_up
view.ResetCamera()
scene = GetAnimationScene()
scene.UpdateAnimationUsingDataTimeSteps()
times = particles.TimestepValues  # a list, or one number for a single frame
times = list(times) if hasattr(times, "__len__") else [times]
scene.AnimationTime = times[-1] if times else 0.0  # the last frame; play to see the run
shown.RescaleTransferFunctionToDataRange(False, True)  # the colour scale of that frame's speeds
Render()
)py",
                     fmt::arg("center", triple(v.center)), fmt::arg("axis", triple(v.axis)), fmt::arg("up", triple(v.up)),
                     fmt::arg("camera", triple(camera)));
}

void write_paraview_script(const std::filesystem::path& run_dir, const ParaviewView& view) {
  write_file_atomically(run_dir / "paraview.py", paraview_script(view));
}

}  // namespace grancal::drum
