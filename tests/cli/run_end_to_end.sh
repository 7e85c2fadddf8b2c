#!/usr/bin/env bash
# `grancal run` end to end on a tiny case: summary.json with its required keys, series.csv,
# run.pvd + vtk/*.vtp (valid XML, arrays of the declared sizes), snapshot.png.
# Usage: bash run_end_to_end.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
# Debian's python3 has python3-vtk9 (VTK's own reader checks the VTK files); a python3 of
# another installation earlier on the PATH would not
py=/usr/bin/python3; [ -x "$py" ] || py=python3
"$grancal" run "$root/tests/cli/run/tiny.toml" --out "$work/out" --threads 2 --quiet >"$work/log" 2>&1 || {
  cat "$work/log"; echo "FAIL: grancal run failed"; exit 1; }
grep -q "dynamic angle of repose" "$work/log" || { cat "$work/log"; echo "FAIL: no summary printed"; exit 1; }
[ -s "$work/out/case.toml" ] || { echo "FAIL: no case.toml record"; exit 1; }
[ ! -e "$work/out/checkpoint.bin" ] || { echo "FAIL: checkpoint left after a finished run"; exit 1; }
"$py" "$root/tests/cli/run/check_outputs.py" "$work/out" || exit 1
# the recorded case.toml runs again to the same case (same particle count)
# (with ASCII VTK files, which VTK's reader reads too)
"$grancal" run "$work/out/case.toml" --out "$work/again" --threads 2 --quiet --set rotation.duration_s=0.02 \
  --set output.vtk_format=ascii --set output.vtk_interval_s=0.01 >"$work/log2" 2>&1 || {
  cat "$work/log2"; echo "FAIL: rerunning case.toml failed"; exit 1; }
"$py" - "$work/out/summary.json" "$work/again/summary.json" "$work/again" <<'PY'
import json, os, sys
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["particles"] == b["particles"], (a["particles"], b["particles"])
assert abs(b["simulated_s"] - 0.02) < 1e-4, b["simulated_s"]
for name in ("particles_00001.vtp", "walls_0_00001.vtp"):
    path = os.path.join(sys.argv[3], "vtk", name)
    text = open(path).read()
    assert 'format="ascii"' in text and "appended" not in text, path
    r = vtkXMLPolyDataReader(); r.SetFileName(path); r.Update()
    n = r.GetOutput().GetNumberOfPoints()
    assert n == (b["particles"] if name.startswith("particles") else n) and n > 0, (path, n)
PY
# analyze the run folder: from its own angle series, the same numbers as summary.json;
# --series writes one row per sample; --from-time drops the earlier ones; --frames
# measures the VTK frames instead (one sample per frame)
"$grancal" analyze "$work/out" --json --series "$work/angle.csv" >"$work/all.json" 2>"$work/alog" || {
  cat "$work/alog"; echo "FAIL: analyze failed"; exit 1; }
cmp -s "$work/angle.csv" "$work/out/angle.csv" || { echo "FAIL: analyze --series differs from the run's angle.csv"; exit 1; }
# halfway between the first two samples
second=$(python3 -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); print((float(r[0]['time_s'])+float(r[1]['time_s']))/2)" "$work/angle.csv")
"$grancal" analyze "$work/out" --json --from-time "$second" >"$work/late.json" 2>>"$work/alog" || {
  cat "$work/alog"; echo "FAIL: analyze --from-time failed"; exit 1; }
"$grancal" analyze "$work/out" --json --frames >"$work/frames.json" 2>>"$work/alog" || {
  cat "$work/alog"; echo "FAIL: analyze --frames failed"; exit 1; }
"$grancal" analyze "$work/out" >"$work/text" 2>>"$work/alog"
grep -q "measured from the angle series" "$work/text" || { cat "$work/text"; echo "FAIL: analyze does not say what it used"; exit 1; }
python3 - "$work/angle.csv" "$work/all.json" "$work/late.json" "$work/frames.json" "$work/out/summary.json" "$work/out/run.pvd" <<'PY'
import csv, json, sys
import xml.etree.ElementTree as ET
series, whole, late, frames, summary, pvd = sys.argv[1:7]
rows = list(csv.DictReader(open(series)))
w, l, f, s = (json.load(open(p)) for p in (whole, late, frames, summary))
assert w["samples_total"] == len(rows), (w["samples_total"], len(rows))
assert l["samples_total"] == len(rows) - 1, (l["samples_total"], len(rows))
assert l["window"]["rule"] == "from_time", l["window"]
for k in ("angle_deg", "window", "steady", "steady_from_s", "regime", "first_avalanche_s", "features", "samples_total"):
    assert w[k] == s[k], (k, w[k], s[k])  # analyze of the run folder = the run's own summary
assert w["schema_version"] == s["schema_version"] == 2
assert w["source"]["kind"] == "angle series" and f["source"]["kind"] == "snapshots", (w["source"], f["source"])
n_frames = sum(1 for d in ET.parse(pvd).getroot().iter("DataSet") if d.get("group") == "particles")
assert f["samples_total"] == n_frames, (f["samples_total"], n_frames)
assert f["regime"] == "insufficient data", f["regime"]  # 5 frames cannot name a regime
assert all(float(r["mean_speed_m_s"]) >= 0 for r in rows)
assert "first_avalanche_s" in w and "mean_particle_speed_m_s" in w
PY
set +e
"$grancal" analyze "$work/out" --from-time 99 >/dev/null 2>"$work/elog"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "from-time" "$work/elog" || { cat "$work/elog"; echo "FAIL: --from-time past the end gave rc $rc"; exit 1; }
# paraview.py: rewritten by grancal paraview, valid Python, naming collections that VTK reads
"$grancal" paraview "$work/out" --no-open >"$work/pv.log" 2>&1 || { cat "$work/pv.log"; echo "FAIL: grancal paraview"; exit 1; }
"$py" - "$work/out" <<'PY'
import os, py_compile, sys
import xml.etree.ElementTree as ET
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
run = sys.argv[1]
py_compile.compile(os.path.join(run, "paraview.py"), doraise=True)
for name in ("particles.pvd", "walls.pvd"):
    entries = ET.parse(os.path.join(run, "vtk", name)).getroot().findall("./Collection/DataSet")
    assert len(entries) >= 2, (name, len(entries))
    for e in entries:
        r = vtkXMLPolyDataReader(); r.SetFileName(os.path.join(run, "vtk", e.get("file"))); r.Update()
        assert r.GetOutput().GetNumberOfPoints() > 0, e.get("file")
PY
# the README tour's LIGGGHTS stand-ins: dumps from the run's frames, a run from the first as a
# LIGGGHTS bed, analyze of the dumps
"$py" "$root/examples/liggghts/dumps_from_run.py" "$work/out" "$work/post" >"$work/dumps.log" 2>&1 || {
  cat "$work/dumps.log"; echo "FAIL: dumps_from_run.py"; exit 1; }
"$grancal" run "$root/tests/cli/run/tiny.toml" --from-bed "$work/post/dump.settled" --out "$work/lig" --threads 2 --quiet \
  --set rotation.duration_s=0.02 >"$work/lig.log" 2>&1 || { cat "$work/lig.log"; echo "FAIL: --from-bed a dump"; exit 1; }
"$grancal" analyze "$work"/post/main.dump.* --case "$root/tests/cli/run/tiny.toml" --dt 1e-6 --json >"$work/dumps.json" 2>>"$work/alog" || {
  cat "$work/alog"; echo "FAIL: analyze of the dumps"; exit 1; }
python3 - "$work/out/summary.json" "$work/lig/summary.json" "$work/dumps.json" "$work/frames.json" <<'PY'
import json, sys
run, lig, dumps, frames = (json.load(open(p)) for p in sys.argv[1:5])
assert lig["particles"] == run["particles"], (lig["particles"], run["particles"])
assert dumps["samples_total"] == frames["samples_total"], (dumps["samples_total"], frames["samples_total"])
# the same snapshots measured from the dumps (9 digits) and from the VTK frames
assert abs(dumps["angle_deg"]["mean"] - frames["angle_deg"]["mean"]) < 1e-3, (dumps["angle_deg"], frames["angle_deg"])
PY
# a run folder with neither an angle series nor frames: say what is missing
mkdir "$work/empty"
set +e
"$grancal" analyze "$work/empty" --radius 0.01 >/dev/null 2>"$work/elog"; rc=$?
set -e
[ "$rc" -ne 0 ] && grep -q "angle_interval_s" "$work/elog" || { cat "$work/elog"; echo "FAIL: empty run folder gave rc $rc"; exit 1; }
set +e
"$grancal" paraview "$work/empty" --no-open >/dev/null 2>"$work/elog"; rc=$?
set -e
[ "$rc" -ne 0 ] && grep -q "case.toml" "$work/elog" || { cat "$work/elog"; echo "FAIL: paraview of an empty folder gave rc $rc"; exit 1; }
echo "PASS: run wrote summary, series, VTK and snapshot; analyze agrees with the summary; --series, --from-time, --frames"
