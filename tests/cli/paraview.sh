#!/usr/bin/env bash
# A run folder opened in a real ParaView: pvbatch runs its paraview.py (spheres at their
# radius, coloured by speed, the walls cut open on the camera's side), the pipeline is
# checked (tests/cli/paraview/check_in_paraview.py) and a screenshot is written and checked
# for a picture (not a blank frame). ParaView is not one of grancal's build packages (about
# 900 MB installed): without pvbatch this test is skipped (exit 77), with it (apt-get install
# paraview xvfb xauth) it runs. Usage: bash paraview.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
command -v pvbatch >/dev/null || { echo "SKIP: pvbatch (Debian package paraview) is not installed"; exit 77; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$grancal" run "$root/tests/cli/run/tiny.toml" --out "$work/out" --threads 2 --quiet --set output.vtk_interval_s=0.05 \
  >"$work/log" 2>&1 || { cat "$work/log"; echo "FAIL: grancal run failed"; exit 1; }
# pvbatch renders offscreen where ParaView was built for it; Debian's needs an X display
run_pv=(pvbatch)
if [ -z "${DISPLAY:-}" ]; then
  command -v xvfb-run >/dev/null || { echo "SKIP: no X display and no xvfb-run (Debian package xvfb)"; exit 77; }
  run_pv=(xvfb-run -a -s "-screen 0 1024x768x24" pvbatch)
fi
# Debian's paraview needs python3-paraview for its Python, which replaces python3-vtk9
# (grancal's test package; python3-paraview brings the same vtkmodules)
echo "import paraview.simple" >"$work/probe.py"
"${run_pv[@]}" "$work/probe.py" >"$work/probe.log" 2>&1 || {
  echo "SKIP: pvbatch cannot import paraview.simple (install python3-paraview): $(tail -n 1 "$work/probe.log")"; exit 77; }
check() { "${run_pv[@]}" "$root/tests/cli/paraview/check_in_paraview.py" "$work/out" "$work/view.png" >"$work/pv.log" 2>&1; }
# a second try only when the X server itself did not start (xvfb-run's display race)
check || { grep -q "Xvfb failed to start" "$work/pv.log" && sleep 2 && check; } || {
  cat "$work/pv.log"; echo "FAIL: paraview.py in ParaView"; exit 1; }
grep "paraview check:" "$work/pv.log"
py=/usr/bin/python3; [ -x "$py" ] || py=python3
"$py" - "$work/view.png" <<'PY'
import sys
from vtkmodules.vtkIOImage import vtkPNGReader
r = vtkPNGReader(); r.SetFileName(sys.argv[1]); r.Update()
img = r.GetOutput(); w, h, _ = img.GetDimensions()
a = img.GetPointData().GetScalars()
colours = set()
for i in range(0, w * h, 97):
    colours.add(tuple(int(a.GetComponent(i, c)) for c in range(3)))
assert (w, h) == (800, 600), (w, h)
assert len(colours) > 20, ("the screenshot is (nearly) blank", len(colours))
print("screenshot %dx%d, %d distinct colours sampled" % (w, h, len(colours)))
PY
[ -n "${GRANCAL_PARAVIEW_SCREENSHOT:-}" ] && cp "$work/view.png" "$GRANCAL_PARAVIEW_SCREENSHOT"
echo "OK"
