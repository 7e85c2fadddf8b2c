#!/usr/bin/env bash
# The sequential design end to end on a synthetic experiment with a slipping step: the
# campaign stops within its budget, the truth lies inside the 95 % credible region
# (--credibility), the console says what is pinned; a second process on the running
# campaign's folder is refused; a SIGKILL in the middle and --resume lose and repeat
# nothing, also when the kill leaves a start set half done, and the store alone resumes in a new
# folder to the same runs; --answer-so-far reads the posterior of a store without writing; two sets in flight place the same
# sets whatever the timing; screening runs far sets at one speed; bad input is refused before any
# run (a budget below the start design, bounds that exclude every stored run, bad
# --credibility points).
# Usage: bash calibrate_sequential.sh <grancal> <repo-root>
set -uo pipefail
grancal=$1; root=$2
command -v sqlite3 >/dev/null || { echo "FAIL: needs the sqlite3 command-line tool (Debian package sqlite3)"; exit 1; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }
campaign=$root/tests/cli/calibrate/sequential.toml
out=$work/out; db=$out/campaign.sqlite

# 1. run, kill after some runs, resume to the end
"$grancal" calibrate "$campaign" --out "$out" --jobs 2 >"$work/first.log" 2>&1 &
pid=$!
for _ in $(seq 1 400); do
  n=0
  [ -e "$db" ] && n=$(sqlite3 -readonly "$db" "SELECT count(*) FROM runs" 2>/dev/null || echo 0)
  [ "${n:-0}" -ge 16 ] && break
  sleep 0.05
done
# a second process on the same folder while the first runs: refused, nothing run or changed
kill -0 "$pid" 2>/dev/null || { cat "$work/first.log"; fail "the campaign ended before the second process"; }
"$grancal" calibrate "$campaign" --out "$out" --resume --jobs 2 >"$work/second-at-once.log" 2>&1
rc=$?
[ "$rc" = 2 ] && grep -q "is in use by another grancal calibrate (pid $pid" "$work/second-at-once.log" \
  || { cat "$work/second-at-once.log"; fail "a second campaign process on one folder was not refused (exit $rc)"; }
kill -KILL "$pid" 2>/dev/null || { cat "$work/first.log"; fail "the campaign ended before the kill"; }
wait "$pid" 2>/dev/null
before=$(sqlite3 "$db" "SELECT count(*) FROM runs")
sqlite3 "$db" "SELECT run, finished_at, angle_mean FROM runs ORDER BY run" >"$work/kept.txt"
mkdir "$work/moved" && sqlite3 "$db" ".backup '$work/moved/campaign.sqlite'"  # the store alone, for 1f
# 1g. --answer-so-far on the killed campaign's store: the posterior of the runs it holds, and
# nothing written into the folder
ok_runs=$(sqlite3 "$db" "SELECT count(*) FROM runs WHERE status = 'ok'")
"$grancal" calibrate "$campaign" --out "$out" --answer-so-far >"$work/sofar.log" 2>&1 || { cat "$work/sofar.log"; fail "--answer-so-far failed"; }
grep -q "Answer so far from .* ($ok_runs successful runs in" "$work/sofar.log" || { cat "$work/sofar.log"; fail "--answer-so-far: not the $ok_runs runs of the store"; }
grep -q "Posterior over the parameters (prior uniform over the bounds; $before runs)" "$work/sofar.log" \
  || { cat "$work/sofar.log"; fail "--answer-so-far: no posterior of the $before stored runs"; }
[ ! -e "$out/calibration.json" ] && [ ! -e "$out/runs.csv" ] || fail "--answer-so-far wrote into the campaign's folder"
# the progress page the killed campaign left shows the answer of its runs so far
grep -q "runs finished so far, not yet the campaign" "$out/report.html" || fail "the progress page shows no answer of the runs so far"
"$grancal" calibrate "$campaign" --out "$out" --resume --jobs 2 >"$work/second.log" 2>&1 || { cat "$work/second.log"; fail "resume failed"; }
grep -q "resume: $before runs finished earlier are kept" "$work/second.log" || { cat "$work/second.log"; fail "resume did not keep the runs"; }
kept=$(sqlite3 "$db" "SELECT run, finished_at, angle_mean FROM runs ORDER BY run" | grep -Fxf "$work/kept.txt" | wc -l)
[ "$kept" = "$before" ] || fail "runs finished before the kill were changed"
total=$(sqlite3 "$db" "SELECT count(*) FROM runs"); distinct=$(sqlite3 "$db" "SELECT count(DISTINCT run) FROM runs")
sets=$(sqlite3 "$db" "SELECT count(DISTINCT point) FROM runs")
[ "$total" = "$distinct" ] || fail "duplicate runs"
[ "$total" = $((2 * sets)) ] || fail "expected 2 runs per set, got $total runs for $sets sets"
[ "$sets" -le 16 ] || fail "the budget of 16 sets was exceeded ($sets)"
grep -q "sequential design: " "$work/second.log" || { cat "$work/second.log"; fail "no stopping message"; }
grep -q "Posterior over the parameters" "$work/second.log" || { cat "$work/second.log"; fail "no posterior on the console"; }
grep -q "sliding friction only bounded below" "$work/second.log" || { cat "$work/second.log"; fail "no identifiability sentence for static friction"; }
[ -s "$out/calibration.json" ] || fail "no calibration.json"

# 1f. the store alone in a new folder (campaign.sqlite as the kill left it, without the run and
# bed folders: what validation/thesis-calibration --save keeps in git): --resume goes on from
# it, keeps its runs and ends with the same runs as the resume in the campaign's own folder
"$grancal" calibrate "$campaign" --out "$work/moved" --resume --jobs 2 >"$work/moved.log" 2>&1 \
  || { cat "$work/moved.log"; fail "resume from the store alone failed"; }
grep -q "resume: $before runs finished earlier are kept" "$work/moved.log" || { cat "$work/moved.log"; fail "resume from the store alone did not keep its runs"; }
runs_of() { sqlite3 "$1" "SELECT run, point, condition_rpm, parameters, status, angle_mean, angle_stderr, regime FROM runs ORDER BY run"; }
if [ "$(runs_of "$work/moved/campaign.sqlite")" != "$(runs_of "$db")" ]; then
  diff <(runs_of "$db") <(runs_of "$work/moved/campaign.sqlite")
  fail "resumed from the store alone, the campaign ended with other runs than resumed in its own folder"
fi
echo "the store alone resumed to the same $total runs"
# 1g (cont.). On the complete campaign, --answer-so-far --json is the answer calibrate wrote at its end;
# a campaign file of another definition (another design seed) is refused
"$grancal" calibrate "$campaign" --out "$out" --answer-so-far --json >"$work/sofar.json" 2>"$work/sofar.err" \
  || { cat "$work/sofar.err"; fail "--answer-so-far --json failed"; }
python3 - "$work/sofar.json" "$out/calibration.json" <<'PY' || fail "--answer-so-far --json differs from calibration.json on the complete campaign"
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
keys = ("posterior", "identifiability", "per_condition_best")
sys.exit(0 if all(a["analysis"][k] == b["analysis"][k] for k in keys) and a["so_far"]["runs_ok"] == b["campaign"]["runs"] else 1)
PY
# and its --credibility of a point is the one read from calibration.json
c1=$("$grancal" calibrate --out "$out" --credibility rolling=0.5,static=0.6 --json)
c2=$("$grancal" calibrate "$campaign" --out "$out" --answer-so-far --credibility rolling=0.5,static=0.6 --json) \
  || fail "--answer-so-far --credibility failed"
[ "$c1" = "$c2" ] || fail "--answer-so-far --credibility $c2, from calibration.json $c1"
sed -e 's|^seed = 3|seed = 4|' "$campaign" >"$work/other.toml"
"$grancal" calibrate "$work/other.toml" --out "$out" --answer-so-far >"$work/log" 2>&1
[ $? = 2 ] && grep -q "belongs to another campaign definition" "$work/log" || { cat "$work/log"; fail "--answer-so-far of another campaign definition: no refusal"; }
echo "--answer-so-far: the posterior of the $before runs after the kill, and the written answer at the end"

# 1b. killed while a start set is half done (one of its two speeds stored), resumed: that set is
# finished, not proposed a second time (the same parameters under a new number), and no two
# sets share parameters. Runs last 0.3-0.6 s here so that the kill lands inside the start
# design. Two sets in flight (batch = 2), so that 1c can check that the design does not
# depend on which run finishes first.
sed -e 's|^duration_s = .*|duration_s = [0.3, 0.6]|' -e 's|^kind = "sequential"|kind = "sequential"\nbatch = 2|' \
  "$campaign" >"$work/slow.toml"
grep -q '^batch = 2' "$work/slow.toml" || fail "the test's campaign has no [design] kind line to add batch to"
slow=$work/slow; sdb=$slow/campaign.sqlite
half_done() { sqlite3 -readonly "$sdb" "SELECT point FROM runs GROUP BY point HAVING count(*) = 1 LIMIT 1" 2>/dev/null; }
halfpoint=""
for attempt in 1 2 3 4 5; do  # a run may finish between the look and the kill: then again
  rm -rf "$slow"
  "$grancal" calibrate "$work/slow.toml" --out "$slow" --jobs 2 >"$work/slow-first.log" 2>&1 &
  pid=$!
  for _ in $(seq 1 1500); do
    n=0
    [ -e "$sdb" ] && n=$(sqlite3 -readonly "$sdb" "SELECT count(*) FROM runs" 2>/dev/null || echo 0)
    [ "${n:-0}" -ge 1 ] && [ "${n:-0}" -le 9 ] && [ -n "$(half_done)" ] && break
    sleep 0.02
  done
  kill -KILL "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  n=$(sqlite3 -readonly "$sdb" "SELECT count(*) FROM runs" 2>/dev/null || echo 0)
  [ "${n:-0}" -le 11 ] && halfpoint=$(half_done)
  [ -n "$halfpoint" ] && break
done
[ -n "$halfpoint" ] || { cat "$work/slow-first.log"; fail "in 5 tries no kill landed on a half-done start set"; }
"$grancal" calibrate "$work/slow.toml" --out "$slow" --resume --jobs 2 >"$work/slow-second.log" 2>&1 \
  || { cat "$work/slow-second.log"; fail "resume of the half-done start set failed"; }
ssets=$(sqlite3 "$sdb" "SELECT count(DISTINCT point) FROM runs")
points=$(sqlite3 "$sdb" "SELECT count(DISTINCT parameters) FROM runs")
[ "$points" = "$ssets" ] || { sqlite3 "$sdb" "SELECT point, parameters FROM runs ORDER BY point"; fail "$ssets sets but only $points distinct parameter sets: a set was run twice"; }
[ "$(sqlite3 "$sdb" "SELECT count(*) FROM runs WHERE point = $halfpoint")" = 2 ] || fail "the half-done set $halfpoint was not finished"
[ "$(sqlite3 "$sdb" "SELECT count(*) FROM runs")" = $((2 * ssets)) ] || fail "expected 2 runs per set after the half-done resume"
echo "half-done start set $halfpoint finished on resume; $ssets sets, all distinct"

# 1c. the same campaign without a kill and with runs of 0-0.05 s: the runs finish in another
# order, yet it places the same sets and stops at the same one (batches without timing,
# docs/CALIBRATION.md)
sed -e 's|^kind = "sequential"|kind = "sequential"\nbatch = 2|' "$campaign" >"$work/fast.toml"
"$grancal" calibrate "$work/fast.toml" --out "$work/fast" --jobs 2 >"$work/fast.log" 2>&1 || { cat "$work/fast.log"; fail "the uninterrupted batch-2 campaign failed"; }
sets_of() { sqlite3 "$1" "SELECT DISTINCT point, parameters FROM runs ORDER BY point"; }
if [ "$(sets_of "$work/fast/campaign.sqlite")" != "$(sets_of "$sdb")" ]; then
  diff <(sets_of "$work/fast/campaign.sqlite") <(sets_of "$sdb")
  fail "batch 2: the killed-and-resumed slow campaign placed other sets than the uninterrupted fast one"
fi
echo "batch 2: the same $ssets sets with slow runs, a kill and a resume as with fast runs"

# 1d. screening at 30 rpm with 3 deg: sets far from 46.5 deg there run that speed alone, the
# others both speeds; the truth stays inside the 95 % region
sed -e 's|^kind = "sequential"|kind = "sequential"\nscreen_deg = 3.0\nscreen_rpm = 30|' "$campaign" >"$work/screen.toml"
"$grancal" calibrate "$work/screen.toml" --out "$work/screen" --jobs 2 >"$work/screen.log" 2>&1 || { cat "$work/screen.log"; fail "the screening campaign failed"; }
qdb=$work/screen/campaign.sqlite
one=$(sqlite3 "$qdb" "SELECT count(*) FROM (SELECT point FROM runs GROUP BY point HAVING count(*) = 1 AND max(condition_rpm) = 30 AND abs(max(angle_mean) - 46.5) > 3)")
two=$(sqlite3 "$qdb" "SELECT count(*) FROM (SELECT point FROM runs GROUP BY point HAVING count(*) = 2)")
all=$(sqlite3 "$qdb" "SELECT count(DISTINCT point) FROM runs")
[ "$one" -ge 1 ] && [ "$two" -ge 1 ] && [ $((one + two)) = "$all" ] \
  || { sqlite3 "$qdb" "SELECT point, condition_rpm, angle_mean FROM runs ORDER BY run"; fail "screening: $one screened-out and $two full sets of $all"; }
grep -q "screened out at 30 rpm" "$work/screen.log" || { cat "$work/screen.log"; fail "screening: no screened-out set on the console"; }
c=$("$grancal" calibrate --out "$work/screen" --credibility rolling=0.5,static=0.6 --json) || fail "--credibility (screening) failed"
python3 -c "import json,sys; c=json.loads(sys.argv[1])['credibility']; sys.exit(0 if c < 0.95 else 1)" "$c" || fail "screening: truth outside the 95 % region: $c"
echo "screening: $one of $all sets screened out (one run each), $two with both speeds; truth credibility $c"

# 1e. a measured angle that the start design's full sets stay below at one speed, where a set
# screened out above the measured angle at the screening speed did not run: said as a note
# naming that set, at the start and in the answer, not warned of as beyond the box (the angle here rises with static friction
# alone, 20 deg over the box; 10 rpm asks 49 deg, 30 rpm 40 deg +- 3: the sets with static
# friction above about 0.58 are screened out above it, and the others reach at most 42 deg at 10 rpm)
sed -e 's|^kind = "sequential"|kind = "sequential"\nscreen_deg = 3.0\nscreen_rpm = 30|' \
    -e 's|^angle = .*|angle = "30 + 20*static + 0.05*rpm"|' -e 's|^noise_deg = .*|noise_deg = 0.0|' \
    -e 's|^slipping_when = .*||' -e 's|^budget = 16|budget = 7|' \
    -e 's|^angle_deg = 45.5|angle_deg = 49.0|' -e 's|^angle_deg = 46.5|angle_deg = 40.0|' "$campaign" >"$work/reach.toml"
"$grancal" calibrate "$work/reach.toml" --out "$work/reach" --jobs 2 >"$work/reach.log" 2>&1 || { cat "$work/reach.log"; fail "the reach campaign failed"; }
grep -q "condition 10 rpm: the measured angle 49 deg lies outside the .* deg the start design reached at this speed; but set(s) [0-9, ]*, screened out at 30 rpm above the measured angle there, did not run this speed" "$work/reach.log" \
  || { cat "$work/reach.log"; fail "no note of the screened-out sets above the measured angle"; }
! grep -q "warning: condition 10 rpm" "$work/reach.log" || { cat "$work/reach.log"; fail "warned of 10 rpm as beyond the box"; }
# and the answer's note says the same (not "no parameter set in the box may reproduce it")
grep -q "note: condition 10 rpm: .*screened out past the measured angle at 30 rpm, did not run this speed and may reach it" "$work/reach.log" \
  || { cat "$work/reach.log"; fail "the answer's note does not name the screened-out sets"; }
echo "reach: $(grep -o "but set(s) [0-9, ]*, screened out" "$work/reach.log")"
# on --resume of a store past its start design, the same check runs once over every stored set
# (not the start design's alone again), and says so
"$grancal" calibrate "$work/reach.toml" --out "$work/reach" --resume --jobs 2 >"$work/reach-resume.log" 2>&1 \
  || { cat "$work/reach-resume.log"; fail "the reach campaign's resume failed"; }
grep -q "condition 10 rpm: the measured angle 49 deg lies outside the .* deg the 7 sets finished so far reached at this speed; but set(s) [0-9, ]*7, screened out at 30 rpm" "$work/reach-resume.log" \
  || { cat "$work/reach-resume.log"; fail "the resume's note does not check the stored sets past the start design"; }
! grep -q "the start design reached" "$work/reach-resume.log" || { cat "$work/reach-resume.log"; fail "the resume repeats the start design's note"; }

# 2. the truth inside the 95 % region; a far point outside
c=$("$grancal" calibrate --out "$out" --credibility rolling=0.5,static=0.6 --json) || fail "--credibility failed"
python3 -c "import json,sys; c=json.loads(sys.argv[1])['credibility']; sys.exit(0 if c < 0.95 else 1)" "$c" || fail "truth outside the 95 % region: $c"
c=$("$grancal" calibrate --out "$out" --credibility rolling=0.0,static=0.1 --json) || fail "--credibility failed"
python3 -c "import json,sys; c=json.loads(sys.argv[1])['credibility']; sys.exit(0 if c > 0.99 else 1)" "$c" || fail "a far point is inside: $c"
echo "sets: $sets, killed after $before runs; truth credibility ok"

# 3. bad --credibility points
for bad in "rolling=0.5" "rolling=0.5,mu=0.3" "rolling=0.5,static=1.5" "rolling=x,static=0.5" "rolling=0.5,static=0.5,rolling=0.1"; do
  "$grancal" calibrate --out "$out" --credibility "$bad" >"$work/log" 2>&1 && fail "--credibility $bad accepted"
  grep -q "credibility" "$work/log" || { cat "$work/log"; fail "--credibility $bad: unclear message"; }
done

# 4. bounds that exclude every stored run, on --resume: refused, database untouched
sed -e 's|^bounds = \[0.0, 1.0\]|bounds = [2.0, 3.0]|' "$campaign" >"$work/moved.toml"
sum=$(md5sum <"$db")
"$grancal" calibrate "$work/moved.toml" --out "$out" --resume >"$work/log" 2>&1
[ $? = 2 ] && grep -q "exclude every one" "$work/log" || { cat "$work/log"; fail "bounds excluding every run: no refusal"; }
[ "$(md5sum <"$db")" = "$sum" ] || fail "the database was modified"

# 5. a budget smaller than the start design: refused before any run, naming the file
sed -e 's|^budget = 16|budget = 4|' "$campaign" >"$work/small.toml"
"$grancal" calibrate "$work/small.toml" --out "$work/small" >"$work/log" 2>&1
[ $? = 2 ] && grep -q "small.toml" "$work/log" && grep -q "smaller than the start design" "$work/log" || { cat "$work/log"; fail "small budget"; }
[ ! -e "$work/small/campaign.sqlite" ] || fail "a database was created for a refused campaign"
# 6. the example campaigns are valid as shipped
for f in "$root"/examples/*calibration*.toml; do
  "$grancal" calibrate "$f" --check >"$work/log" 2>&1 || { cat "$work/log"; fail "$f is refused"; }
done
echo "PASS: sequential campaign within budget, truth inside, resumed without loss, bad input refused"
