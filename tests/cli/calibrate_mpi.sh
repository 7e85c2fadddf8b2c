#!/usr/bin/env bash
# An MPI campaign with 3 ranks (1 coordinator, 2 workers) on the synthetic experiment.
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
