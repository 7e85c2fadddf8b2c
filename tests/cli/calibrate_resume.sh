#!/usr/bin/env bash
# Kill a synthetic campaign with SIGKILL in the middle, then --resume it: every run that had
# finished is kept as it was (not run again), the campaign completes with no duplicate and
# no loss. Usage: bash calibrate_resume.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
command -v sqlite3 >/dev/null || { echo "FAIL: needs the sqlite3 command-line tool (Debian package sqlite3)"; exit 1; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
campaign=$root/tests/cli/calibrate/synthetic.toml
out=$work/out
db=$out/campaign.sqlite

"$grancal" calibrate "$campaign" --out "$out" --jobs 3 --no-answer >"$work/first.log" 2>&1 &
pid=$!
# wait until some runs have finished, then kill the coordinator outright
for _ in $(seq 1 200); do
  n=0  # never let the sqlite3 tool create the database before grancal does
  [ -e "$db" ] && n=$(sqlite3 -readonly "$db" "SELECT count(*) FROM runs" 2>/dev/null || echo 0)
  [ "${n:-0}" -ge 6 ] && break
  sleep 0.05
done
kill -KILL "$pid" 2>/dev/null || { cat "$work/first.log"; echo "FAIL: the campaign ended before the kill"; exit 1; }
wait "$pid" 2>/dev/null || true
before=$(sqlite3 "$db" "SELECT count(*) FROM runs")
echo "killed after $before finished runs"
[ "$before" -ge 6 ] || { echo "FAIL: expected >= 6 finished runs before the kill"; exit 1; }
[ "$before" -lt 24 ] || { echo "FAIL: the campaign finished before the kill; nothing tested"; exit 1; }
sqlite3 "$db" "SELECT run, finished_at, angle_mean, wall_s FROM runs ORDER BY run" >"$work/kept.txt"

"$grancal" calibrate "$campaign" --out "$out" --resume --jobs 3 >"$work/second.log" 2>&1 || {
  cat "$work/second.log"; echo "FAIL: resume failed"; exit 1; }
grep -q "resume: $before runs finished earlier are kept" "$work/second.log" || {
  cat "$work/second.log"; echo "FAIL: resume did not report the kept runs"; exit 1; }

total=$(sqlite3 "$db" "SELECT count(*) FROM runs")
distinct=$(sqlite3 "$db" "SELECT count(DISTINCT run) FROM runs")
ok=$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'ok'")
minmax=$(sqlite3 "$db" "SELECT min(run) || '-' || max(run) FROM runs")
[ "$total" = 24 ] && [ "$distinct" = 24 ] && [ "$ok" = 24 ] && [ "$minmax" = "1-24" ] || {
  echo "FAIL: expected runs 1-24 once each and ok, got total=$total distinct=$distinct ok=$ok range=$minmax"; exit 1; }
# the runs kept from before the kill are unchanged (not run again)
sqlite3 "$db" "SELECT run, finished_at, angle_mean, wall_s FROM runs ORDER BY run" | grep -Fxf "$work/kept.txt" | wc -l >"$work/n"
[ "$(cat "$work/n")" = "$before" ] || { echo "FAIL: runs finished before the kill were changed"; exit 1; }
# the second session started only the missing runs
started=$(grep -c "^" <(ls "$out/runs"))
[ "$started" = 24 ] || { echo "FAIL: expected 24 run folders, found $started"; exit 1; }
[ -s "$out/calibration.json" ] && [ -s "$out/runs.csv" ] || { echo "FAIL: no answer files"; exit 1; }
[ "$(wc -l <"$out/runs.csv")" = 25 ] || { echo "FAIL: runs.csv should have 24 rows and a header"; exit 1; }
echo "PASS: killed at $before/24, resumed to 24/24 with no duplicate and no loss"
