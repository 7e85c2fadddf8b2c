#!/usr/bin/env bash
# [experiment] speed_ladder: one child per parameter set runs through both speeds, and each
# speed's record is the one separate runs give (the synthetic stand-in measures each stage
# with the seed of the run it stands for, so the angles must agree to the last digit); the
# ladder's folder holds both stages; a resumed ladder campaign is complete.
# Usage: bash calibrate_ladder.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
command -v sqlite3 >/dev/null || { echo "FAIL: needs the sqlite3 command-line tool (Debian package sqlite3)"; exit 1; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
separate=$root/tests/cli/calibrate/synthetic.toml
ladder=$work/ladder.toml
sed 's/^threads_per_run = 1$/threads_per_run = 1\nspeed_ladder = true/' "$separate" >"$ladder"
grep -q '^speed_ladder = true$' "$ladder" || { echo "FAIL: could not write the ladder campaign"; exit 1; }

"$grancal" calibrate "$separate" --out "$work/separate" --jobs 2 --no-answer >"$work/separate.log" 2>&1 || {
  cat "$work/separate.log"; echo "FAIL: the separate-runs campaign failed"; exit 1; }
"$grancal" calibrate "$ladder" --out "$work/ladder" --jobs 2 --no-answer >"$work/ladder.log" 2>&1 || {
  cat "$work/ladder.log"; echo "FAIL: the ladder campaign failed"; exit 1; }
grep -q "speed ladder: one run per parameter set" "$work/ladder.log" || { cat "$work/ladder.log"; echo "FAIL: no ladder notice"; exit 1; }

query="SELECT run, point, condition_rpm, status, angle_mean, angle_stderr, regime FROM runs ORDER BY run"
sqlite3 "$work/separate/campaign.sqlite" "$query" >"$work/separate.txt"
sqlite3 "$work/ladder/campaign.sqlite" "$query" >"$work/ladder.txt"
[ "$(wc -l <"$work/ladder.txt")" = 24 ] || { cat "$work/ladder.txt"; echo "FAIL: expected 24 runs from the ladder"; exit 1; }
diff "$work/separate.txt" "$work/ladder.txt" || { echo "FAIL: the ladder's records differ from the separate runs'"; exit 1; }
# one child (folder) per set: the run at the lowest speed holds the ladder
folders=$(ls "$work/ladder/runs" | wc -l)
[ "$folders" = 12 ] || { ls "$work/ladder/runs"; echo "FAIL: expected 12 ladder folders, found $folders"; exit 1; }
python3 - "$work/ladder/runs/run_0001/summary.json" <<'PY' || { echo "FAIL: the ladder's summary lacks its stages"; exit 1; }
import json, sys
s = json.load(open(sys.argv[1]))
assert [st["rpm"] for st in s["stages"]] == [10, 30], s.get("stages")
PY
# a resumed, complete ladder campaign runs nothing again
"$grancal" calibrate "$ladder" --out "$work/ladder" --resume --jobs 2 --no-answer >"$work/again.log" 2>&1 || {
  cat "$work/again.log"; echo "FAIL: resume failed"; exit 1; }
grep -q "resume: 24 runs finished earlier are kept" "$work/again.log" || { cat "$work/again.log"; echo "FAIL: resume ran again"; exit 1; }
echo "PASS: 12 ladders gave the 24 records of 24 separate runs, bit for bit"
