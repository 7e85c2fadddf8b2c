# Run by pvbatch (ParaView's own Python): executes a run folder's paraview.py as a user's
# ParaView would, then checks what it built and saves a screenshot.
# Usage: pvbatch check_in_paraview.py RUN_DIR OUT.png
import math
import sys

from paraview.simple import FindSource, GetActiveView, SaveScreenshot

run_dir, png = sys.argv[1], sys.argv[2]
script = run_dir + "/paraview.py"
exec(compile(open(script).read(), script, "exec"), {"__file__": script, "__name__": "__main__"})

particles = FindSource("particles")
spheres = FindSource("spheres")
cut = FindSource("walls cut open")
assert particles is not None and spheres is not None and cut is not None, "paraview.py did not build its pipeline"
particles.UpdatePipeline()
spheres.UpdatePipeline()
cut.UpdatePipeline()
n = particles.GetDataInformation().GetNumberOfPoints()
assert n > 0, "the particle collection holds no points"
# every particle becomes one sphere: a glyph of theta 12 x phi 8 has 12 * (8 - 2) + 2 points
glyph_points = spheres.GetDataInformation().GetNumberOfPoints()
assert glyph_points == n * (12 * 6 + 2), (glyph_points, n)
# spheres drawn at their radius: the glyphs' bounds are the centres' bounds grown by r
r_range = particles.PointData["radius"].GetRange()
pb = particles.GetDataInformation().GetBounds()
sb = spheres.GetDataInformation().GetBounds()
for k in range(3):
    grow_lo, grow_hi = pb[2 * k] - sb[2 * k], sb[2 * k + 1] - pb[2 * k + 1]
    for grow in (grow_lo, grow_hi):
        assert r_range[0] * 0.9 <= grow <= r_range[1] * 1.01, ("sphere radius", k, grow, r_range)
# coloured by speed: the array exists and spans the particles' speeds
speed = spheres.PointData["speed"]
assert speed is not None and speed.GetRange()[1] > 0, "no speed colouring"
# the drum cut open: no wall point on the camera's side of the plane through the centre
view_axis = None
for line in open(script):
    if line.startswith("axis = "):
        view_axis = [float(x) for x in line.split("=", 1)[1].strip(" []\n").split(",")]
    if line.startswith("center = "):
        center = [float(x) for x in line.split("=", 1)[1].strip(" []\n").split(",")]
cb = cut.GetDataInformation().GetBounds()
assert cut.GetDataInformation().GetNumberOfPoints() > 0, "the clipped walls are empty"
k = max(range(3), key=lambda i: abs(view_axis[i]))
if view_axis[k] > 0:
    assert cb[2 * k] >= center[k] - 1e-9, ("walls on the camera's side", cb, center)
else:
    assert cb[2 * k + 1] <= center[k] + 1e-9, ("walls on the camera's side", cb, center)
SaveScreenshot(png, GetActiveView(), ImageResolution=[800, 600])
print("paraview check: %d particles, %d glyph points, radius %.3g-%.3g m, speed up to %.3g m/s, screenshot %s"
      % (n, glyph_points, r_range[0], r_range[1], speed.GetRange()[1], png))
