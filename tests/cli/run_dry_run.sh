#!/usr/bin/env bash
# --dry-run of run and calibrate: the particle-steps and the estimated wall time, nothing
# written. The tiny case: settle cap 0.25 s and 0.2 s of rotation at its dt.
# Usage: bash run_dry_run.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$grancal" run "$root/tests/cli/run/tiny.toml" --dry-run --out "$work/never" --threads 1 >"$work/log" 2>&1 || {
  cat "$work/log"; echo "FAIL: run --dry-run failed"; exit 1; }
[ ! -e "$work/never" ] || { echo "FAIL: run --dry-run wrote the run folder"; exit 1; }
python3 - "$work/log" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
dt = float(re.search(r"dt ([0-9.e+-]+) s", text).group(1))
placed, rotating = map(int, re.search(r"particles: (\d+) placed, (\d+) rotating", text).groups())
settle, rotate = map(float, re.search(r"settle: at most ([0-9.e+]+) steps .*rotation: ([0-9.e+]+) steps", text).groups())
work = float(re.search(r"work: at most ([0-9.e+]+) particle-steps", text).group(1))
rate = float(re.search(r"\): ([0-9.e+]+) particle-steps/s", text).group(1))
assert "fill after a fall of 0.06 s" in text, text  # the rate of the packed fill, not of the loose placement
wall = float(re.search(r"estimated wall time: ([0-9.]+) s", text).group(1))
# tiny.toml: settling.max_time_s 0.25 at 1/100 of the stiffness (10 dt), then at most 0.05 s
# at 1/10 (sqrt(10) dt) and 0.05 s at full stiffness (dt), +0.02 s relaxation after levelling;
# rotation 0.2 s; dt is printed to 3 digits, hence 0.5 % (the exact arithmetic:
# tests/unit/drum/dry_run_test.cpp)
expected = 0.25 / (10 * dt) + 0.05 / (10 ** 0.5 * dt) + (0.05 + 0.02) / dt
assert abs(settle - expected) <= 5e-3 * settle + 3, (settle, expected, dt)
assert abs(rotate - 0.2 / dt) <= 5e-3 * rotate + 1, (rotate, dt)
assert abs(work - (settle * placed + rotate * rotating)) <= 1e-3 * work, work
assert rate > 0 and abs(wall - work / rate) <= 0.01 * wall + 1, (wall, work, rate)
PY
"$grancal" calibrate "$root/tests/cli/calibrate/synthetic.toml" --dry-run --out "$work/cal" >"$work/cal.log" 2>&1 || {
  cat "$work/cal.log"; echo "FAIL: calibrate --dry-run failed"; exit 1; }
grep -q "synthetic experiment: no DEM work" "$work/cal.log" && [ ! -e "$work/cal" ] || {
  cat "$work/cal.log"; echo "FAIL: calibrate --dry-run of a synthetic campaign"; exit 1; }
"$grancal" calibrate "$root/examples/quick-calibration.toml" --dry-run --threads-per-run 1 --out "$work/cal2" >"$work/cal2.log" 2>&1 || {
  cat "$work/cal2.log"; echo "FAIL: calibrate --dry-run of the quick calibration failed"; exit 1; }
grep -q "campaign: at most .* particle-steps" "$work/cal2.log" && [ ! -e "$work/cal2" ] || {
  cat "$work/cal2.log"; echo "FAIL: calibrate --dry-run printed no work or wrote a folder"; exit 1; }
echo "PASS: run and calibrate --dry-run print the work and write nothing"
