#!/usr/bin/env bash
# `grancal run --settle-only` writes settled_bed.bin; `--from-bed` starts another run (another
# friction) from it without filling or settling. Usage: bash run_settle_bed.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
case_file=$root/tests/cli/run/tiny.toml
"$grancal" run "$case_file" --out "$work/bed" --settle-only --threads 2 --quiet >"$work/bed.log" 2>&1 || {
  cat "$work/bed.log"; echo "FAIL: --settle-only failed"; exit 1; }
[ -s "$work/bed/settled_bed.bin" ] || { echo "FAIL: no settled_bed.bin"; exit 1; }
grep -q "settled bed:" "$work/bed.log" || { cat "$work/bed.log"; echo "FAIL: settled bed not reported"; exit 1; }
"$grancal" run "$case_file" --out "$work/run" --from-bed "$work/bed/settled_bed.bin" --threads 2 --quiet \
  --set materials.pair.particle.particle.mu=0.3 --set rotation.duration_s=0.05 >"$work/run.log" 2>&1 || {
  cat "$work/run.log"; echo "FAIL: --from-bed failed"; exit 1; }
python3 - "$work/bed/summary.json" "$work/run/summary.json" <<'PY'
import json, sys
bed, run = (json.load(open(p)) for p in sys.argv[1:3])
assert bed["simulated_s"] == 0.0 and bed["settle_s"] > 0.0, bed
assert run["particles"] == bed["particles"], (run["particles"], bed["particles"])
assert run["fill_fraction"] == bed["fill_fraction"], (run["fill_fraction"], bed["fill_fraction"])
assert run["settle_s"] == 0.0, run["settle_s"]
assert abs(run["simulated_s"] - 0.05) < 1e-4, run["simulated_s"]
assert run["lost_particles"] == 0
PY
# a bed from another drum is refused, exit 2
rc=0; "$grancal" run "$case_file" --out "$work/wrong" --from-bed "$work/bed/settled_bed.bin" --quiet \
  --set drum.depth_m=0.014 >"$work/wrong.log" 2>&1 || rc=$?
[ "$rc" = 2 ] && grep -q "settled in a drum" "$work/wrong.log" || { cat "$work/wrong.log"; echo "FAIL: bed of another drum: rc $rc"; exit 1; }
echo "PASS: settle-only bed reused by --from-bed"
