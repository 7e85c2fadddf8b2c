#!/usr/bin/env bash
# `grancal run` end to end on a tiny case: summary.json with its required keys, series.csv,
# run.pvd + vtk/*.vtp (valid XML, arrays of the declared sizes), snapshot.png.
# Usage: bash run_end_to_end.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$grancal" run "$root/tests/cli/run/tiny.toml" --out "$work/out" --threads 2 --quiet >"$work/log" 2>&1 || {
  cat "$work/log"; echo "FAIL: grancal run failed"; exit 1; }
grep -q "dynamic angle of repose" "$work/log" || { cat "$work/log"; echo "FAIL: no summary printed"; exit 1; }
[ -s "$work/out/case.toml" ] || { echo "FAIL: no case.toml record"; exit 1; }
[ ! -e "$work/out/checkpoint.bin" ] || { echo "FAIL: checkpoint left after a finished run"; exit 1; }
python3 "$root/tests/cli/run/check_outputs.py" "$work/out" || exit 1
# the recorded case.toml runs again to the same case (same particle count)
"$grancal" run "$work/out/case.toml" --out "$work/again" --threads 2 --quiet --set rotation.duration_s=0.02 >"$work/log2" 2>&1 || {
  cat "$work/log2"; echo "FAIL: rerunning case.toml failed"; exit 1; }
python3 - "$work/out/summary.json" "$work/again/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
assert a["particles"] == b["particles"], (a["particles"], b["particles"])
assert abs(b["simulated_s"] - 0.02) < 1e-4, b["simulated_s"]
PY
# analyze the run folder: one --series row per VTK frame; --from-time drops the earlier ones
"$grancal" analyze "$work/out" --json --series "$work/angle.csv" >"$work/all.json" 2>"$work/alog" || {
  cat "$work/alog"; echo "FAIL: analyze failed"; exit 1; }
# halfway between the first two frames
second=$(python3 -c "import csv,sys; r=list(csv.DictReader(open(sys.argv[1]))); print((float(r[0]['time_s'])+float(r[1]['time_s']))/2)" "$work/angle.csv")
"$grancal" analyze "$work/out" --json --from-time "$second" >"$work/late.json" 2>>"$work/alog" || {
  cat "$work/alog"; echo "FAIL: analyze --from-time failed"; exit 1; }
python3 - "$work/angle.csv" "$work/all.json" "$work/late.json" <<'PY'
import csv, json, sys
series, whole, late = sys.argv[1:4]
rows = list(csv.DictReader(open(series)))
w, l = json.load(open(whole)), json.load(open(late))
assert w["samples_total"] == len(rows), (w["samples_total"], len(rows))
assert l["samples_total"] == len(rows) - 1, (l["samples_total"], len(rows))
assert all(float(r["mean_speed_m_s"]) >= 0 for r in rows)
assert "first_avalanche_s" in w and "mean_particle_speed_m_s" in w
PY
set +e
"$grancal" analyze "$work/out" --from-time 99 >/dev/null 2>"$work/elog"; rc=$?
set -e
[ "$rc" -eq 2 ] && grep -q "from-time" "$work/elog" || { cat "$work/elog"; echo "FAIL: --from-time past the end gave rc $rc"; exit 1; }
echo "PASS: run wrote summary, series, VTK and snapshot; analyze --series and --from-time"
