#!/usr/bin/env bash
# Ctrl-C (SIGINT) in the middle of `grancal run --threads 1` writes a checkpoint and exits 2;
# `--resume` finishes with the same summary numbers as an uninterrupted run.
# Usage: bash run_resume.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
case_file=$root/tests/cli/run/tiny.toml
"$grancal" run "$case_file" --out "$work/whole" --threads 1 --quiet >"$work/whole.log" 2>&1 || {
  cat "$work/whole.log"; echo "FAIL: uninterrupted run failed"; exit 1; }

"$grancal" run "$case_file" --out "$work/parts" --threads 1 --quiet >"$work/first.log" 2>&1 &
pid=$!
# interrupt once the second particle frame (t = 0.05 s of 0.2 s of rotation) is written
for _ in $(seq 1 3000); do
  [ -e "$work/parts/vtk/particles_00001.vtp" ] && break
  sleep 0.01
done
kill -INT "$pid" 2>/dev/null || { cat "$work/first.log"; echo "FAIL: the run ended before the interrupt"; exit 1; }
rc=0; wait "$pid" || rc=$?
[ "$rc" = 2 ] || { cat "$work/first.log"; echo "FAIL: interrupted run exited $rc, expected 2"; exit 1; }
[ -s "$work/parts/checkpoint.bin" ] || { cat "$work/first.log"; echo "FAIL: no checkpoint after SIGINT"; exit 1; }
[ ! -e "$work/parts/summary.json" ] || { echo "FAIL: the interrupted run finished anyway; nothing tested"; exit 1; }
grep -q -- "--resume" "$work/first.log" || { cat "$work/first.log"; echo "FAIL: no resume hint"; exit 1; }

"$grancal" run --resume "$work/parts" --threads 1 --quiet >"$work/second.log" 2>&1 || {
  cat "$work/second.log"; echo "FAIL: --resume failed"; exit 1; }
[ ! -e "$work/parts/checkpoint.bin" ] || { echo "FAIL: checkpoint left after the resumed run finished"; exit 1; }
python3 - "$work/whole/summary.json" "$work/parts/summary.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
for k in ["particles", "lost_particles", "fill_fraction", "simulated_s", "angle_deg", "mean_drive_torque_N_m"]:
    if a[k] != b[k]:
        print(f"FAIL: {k}: uninterrupted {a[k]}, resumed {b[k]}"); sys.exit(1)
print(f"same summary: {a['particles']} particles, angle {a['angle_deg']['mean']} deg")
PY
cmp -s "$work/whole/series.csv" "$work/parts/series.csv" || { echo "FAIL: series.csv differs after resume"; exit 1; }
echo "PASS: SIGINT checkpointed, --resume gave the uninterrupted result"
