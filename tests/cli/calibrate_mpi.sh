#!/usr/bin/env bash
# MPI campaigns with 3 ranks (1 coordinator, 2 workers) on the synthetic experiment: a full
# factorial (24 runs from 12 fills), then the sequential design (batches placed by the
# posterior as runs finish on the workers): within its budget, 2 runs per set, the truth
# inside the 95 % credible region, the same as the single-process test of that design.
# Usage: bash calibrate_mpi.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
command -v sqlite3 >/dev/null || { echo "FAIL: needs the sqlite3 command-line tool (Debian package sqlite3)"; exit 1; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
out=$work/out
mpirun --allow-run-as-root --oversubscribe -np 3 "$grancal" calibrate "$root/tests/cli/calibrate/synthetic.toml" \
  --out "$out" --threads-per-run 1 >"$work/log" 2>&1 || { cat "$work/log"; echo "FAIL: mpirun failed"; exit 1; }
grep -q "MPI: rank 0 coordinates 2 workers" "$work/log" || { cat "$work/log"; echo "FAIL: not an MPI campaign"; exit 1; }
db=$out/campaign.sqlite
n=$(sqlite3 "$db" "SELECT count(DISTINCT run) FROM runs WHERE status = 'ok'")
[ "$n" = 24 ] || { echo "FAIL: expected 24 ok runs, found $n"; exit 1; }
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs")" = 24 ] || { echo "FAIL: duplicate rows"; exit 1; }
[ "$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE bed_reused = 1")" = 24 ] || { echo "FAIL: beds not reused"; exit 1; }
[ "$(ls "$out/beds" | wc -l)" = 12 ] || { echo "FAIL: expected 12 settled beds"; exit 1; }
[ -s "$out/calibration.json" ] || { echo "FAIL: no calibration.json"; exit 1; }
echo "PASS: 3-rank MPI campaign, 24 runs from 12 fills"

seq=$work/seq
mpirun --allow-run-as-root --oversubscribe -np 3 "$grancal" calibrate "$root/tests/cli/calibrate/sequential.toml" \
  --out "$seq" --threads-per-run 1 >"$work/seq.log" 2>&1 || { cat "$work/seq.log"; echo "FAIL: mpirun (sequential) failed"; exit 1; }
grep -q "MPI: rank 0 coordinates 2 workers" "$work/seq.log" || { cat "$work/seq.log"; echo "FAIL: not an MPI campaign"; exit 1; }
grep -q "sequential design: " "$work/seq.log" || { cat "$work/seq.log"; echo "FAIL: no stopping message"; exit 1; }
db=$seq/campaign.sqlite
total=$(sqlite3 "$db" "SELECT count(*) FROM runs"); distinct=$(sqlite3 "$db" "SELECT count(DISTINCT run) FROM runs")
sets=$(sqlite3 "$db" "SELECT count(DISTINCT point) FROM runs")
[ "$total" = "$distinct" ] || { echo "FAIL: duplicate runs"; exit 1; }
[ "$total" = $((2 * sets)) ] || { echo "FAIL: expected 2 runs per set, got $total for $sets sets"; exit 1; }
[ "$sets" -ge 7 ] && [ "$sets" -le 16 ] || { echo "FAIL: $sets sets: expected the 6 start sets, a batch or more, at most the budget of 16"; exit 1; }
c=$("$grancal" calibrate --out "$seq" --credibility rolling=0.5,static=0.6 --json) || { echo "FAIL: --credibility"; exit 1; }
python3 -c "import json,sys; c=json.loads(sys.argv[1])['credibility']; sys.exit(0 if c < 0.95 else 1)" "$c" || {
  echo "FAIL: truth outside the 95 % region: $c"; exit 1; }
echo "PASS: 3-rank MPI sequential campaign, $sets sets, truth inside the 95 % region"
