#!/usr/bin/env bash
# A photo of a simulated run's bed against `grancal analyze` of the same bed's front layer
# (issue "Angle of repose from photographs", item 6): the quick drum (2,000 DEM spheres,
# 30 rpm) runs one revolution; its snapshot.png (the last state seen from the front end
# wall, as a camera through the front plate sees it) goes through `grancal photo`, and the
# last VTK frame (the same state) through `grancal analyze --front-layer 1`. The two
# line-fit angles agree within 1 deg and name the same high side.
# Usage: bash photo_of_run.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$grancal" run "$root/examples/quick-drum.toml" --out "$work/out" --threads 2 --quiet --set output.vtk_interval_s=0.5 \
  >"$work/log" 2>&1 || { cat "$work/log"; echo "FAIL: grancal run failed"; exit 1; }
"$grancal" photo "$work/out/snapshot.png" --json --overlay "$work/overlay.png" >"$work/photo.json" 2>"$work/plog" || {
  cat "$work/plog"; echo "FAIL: grancal photo of snapshot.png"; exit 1; }
last=$(ls "$work/out/vtk"/particles_*.vtp | sort | tail -1)
"$grancal" analyze "$last" --case "$work/out/case.toml" --front-layer 1 --json >"$work/front.json" 2>"$work/alog" || {
  cat "$work/alog"; echo "FAIL: analyze --front-layer"; exit 1; }
"$grancal" analyze "$last" --case "$work/out/case.toml" --json >"$work/whole.json" 2>>"$work/alog"
python3 - "$work/photo.json" "$work/front.json" "$work/whole.json" "$work/out/summary.json" <<'PY'
import json, sys
photo, front, whole, summary = (json.load(open(p)) for p in sys.argv[1:5])
p, f, w = photo["angle_deg"]["mean"], front["angle_deg"]["mean"], whole["angle_deg"]["mean"]
print("photo of snapshot.png %.2f deg (high side %s), analyze front layer %.2f, whole bed %.2f; run's headline %.2f"
      % (p, photo["high_side"], f, w, summary["angle_deg"]["mean"]))
assert front["source"]["front_layer_diameters"] == 1, front["source"]
assert abs(p - f) <= 1.0, ("photo and front layer differ by more than 1 deg", p, f)
# "+x" (analyze) and "right" (photo): the camera at -y looks along +y with z up, so +x is right
side = {"+x": "right", "-x": "left"}.get(front["high_side"], front["high_side"])
assert side == photo["high_side"], (front["high_side"], photo["high_side"])
PY
echo "OK"
