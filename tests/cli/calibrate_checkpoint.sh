#!/usr/bin/env bash
# A drum campaign killed with SIGKILL while a run is in flight (as at a session's end: the
# runs die with the coordinator) continues that run from its last periodic checkpoint on
# --resume instead of running it again from nothing, and the run's record is the one an
# uninterrupted campaign gives (the same trajectory, so the same angle to the last digit);
# a damaged checkpoint makes the run start afresh; Ctrl-C stops the campaign with its runs'
# checkpoints written and the resume command.
# Usage: bash calibrate_checkpoint.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
command -v sqlite3 >/dev/null || { echo "FAIL: needs the sqlite3 command-line tool (Debian package sqlite3)"; exit 1; }
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
sed 's/^duration_s = 0.2$/duration_s = 3.0/' "$root/tests/cli/run/tiny.toml" >"$work/case.toml"
grep -q '^duration_s = 3.0$' "$work/case.toml" || { echo "FAIL: could not write the case"; exit 1; }
cat >"$work/campaign.toml" <<'TOML'
[campaign]
name = "cli-checkpoint"
base_case = "case.toml"

[experiment]
kind = "drum"
threads_per_run = 1
speed_key = "rotation.speed_rpm"

[[parameter]]
name = "static"
key = "materials.pair.particle.particle.mu"
levels = [0.5]

[[condition]]
rpm = 50
angle_deg = 30
uncertainty_deg = 0.5
TOML
# kill -9 the campaign PID, then wait (at most 5 s) until its runs, which die with it
# (PR_SET_PDEATHSIG), are gone; fails if PID had already ended
kill_campaign() {
  local children c
  children=$(cat /proc/"$1"/task/*/children 2>/dev/null || true)
  kill -KILL "$1" 2>/dev/null || return 1
  wait "$1" 2>/dev/null || true
  for c in $children; do
    for _ in $(seq 1 500); do
      { [ -e /proc/"$c" ] && [ "$(cut -d' ' -f3 /proc/"$c"/stat 2>/dev/null)" != Z ]; } || break
      sleep 0.01
    done
  done
}
# kill_during_rotation OUT LOG: starts the campaign into OUT with a checkpoint every 0.05 s
# and kills it (kill_campaign) once its run has written a checkpoint in the rotation (a VTK
# frame after the first)
kill_during_rotation() {
  local run=$1/runs/run_0001 pid
  "$grancal" calibrate "$work/campaign.toml" --out "$1" --jobs 1 --no-answer --checkpoint-every 0.05 >"$2" 2>&1 &
  pid=$!
  for _ in $(seq 1 6000); do
    [ -e "$run/checkpoint.bin" ] && [ -e "$run/vtk/particles_00002.vtp" ] && break
    sleep 0.01
  done
  kill_campaign "$pid" || { cat "$2"; echo "FAIL: the campaign ended before the kill"; exit 1; }
}
query="SELECT run, status, angle_mean, angle_std, angle_stderr, angle_samples, regime, simulated_s FROM runs ORDER BY run"

"$grancal" calibrate "$work/campaign.toml" --out "$work/whole" --jobs 1 --no-answer >"$work/whole.log" 2>&1 || {
  cat "$work/whole.log"; echo "FAIL: the uninterrupted campaign failed"; exit 1; }
sqlite3 "$work/whole/campaign.sqlite" "$query" >"$work/whole.txt"

out=$work/parts
run=$out/runs/run_0001
kill_during_rotation "$out" "$work/first.log"
[ ! -e "$run/summary.json" ] || { echo "FAIL: the run finished before the kill; nothing tested"; exit 1; }
[ -s "$run/checkpoint.bin" ] || { cat "$run/run.log"; echo "FAIL: the killed run left no checkpoint"; exit 1; }
[ -s "$run/job.json" ] || { echo "FAIL: the run's folder has no job.json"; exit 1; }

"$grancal" calibrate "$work/campaign.toml" --out "$out" --resume --jobs 1 --no-answer >"$work/second.log" 2>&1 || {
  cat "$work/second.log"; echo "FAIL: the resumed campaign failed"; exit 1; }
grep -q "run 1 continues from the checkpoint its earlier try left" "$work/second.log" || {
  cat "$work/second.log"; echo "FAIL: the resumed campaign did not continue the run from its checkpoint"; exit 1; }
grep -q "resumed from .*checkpoint.bin at phase 2" "$run/run.log" || {
  cat "$run/run.log"; echo "FAIL: the run's log does not show a resume in its rotation"; exit 1; }
[ "$(grep -c "^drum: D = " "$run/run.log")" = 2 ] || {
  cat "$run/run.log"; echo "FAIL: the run's log should hold its first try and its continuation"; exit 1; }
[ ! -e "$run/checkpoint.bin" ] || { echo "FAIL: the finished run kept its checkpoint"; exit 1; }
sqlite3 "$out/campaign.sqlite" "$query" >"$work/parts.txt"
diff "$work/whole.txt" "$work/parts.txt" || { echo "FAIL: the continued run's record differs from the uninterrupted one's"; exit 1; }

# a checkpoint that the continued run refuses (here: cut short, as a full disk might leave it)
# costs only the time: the run is started again from nothing, with a warning, and its record is
# the uninterrupted one
out=$work/damaged
run=$out/runs/run_0001
kill_during_rotation "$out" "$work/d1.log"
[ -s "$run/checkpoint.bin" ] || { echo "FAIL: no checkpoint to damage"; exit 1; }
truncate -s 1000 "$run/checkpoint.bin"
"$grancal" calibrate "$work/campaign.toml" --out "$out" --resume --jobs 1 --no-answer >"$work/d2.log" 2>&1 || {
  cat "$work/d2.log"; echo "FAIL: the resume with a damaged checkpoint failed"; exit 1; }
grep -q "run 1: its continuation from the checkpoint failed (exit status 2: .*checkpoint.*); starting it again from nothing" "$work/d2.log" || {
  cat "$work/d2.log"; echo "FAIL: no warning that the damaged checkpoint was refused and the run started afresh"; exit 1; }
sqlite3 "$out/campaign.sqlite" "$query" >"$work/damaged.txt"
diff "$work/whole.txt" "$work/damaged.txt" || { echo "FAIL: the run started afresh differs from the uninterrupted one"; exit 1; }

# Ctrl-C (SIGINT to the coordinator; SIGTERM goes the same way): the run in flight is asked to
# write its checkpoint and stop, nothing is recorded for it, the campaign exits 2 with the
# resume command, and --resume continues the run to the same record
out=$work/ctrl-c
run=$out/runs/run_0001
"$grancal" calibrate "$work/campaign.toml" --out "$out" --jobs 1 --no-answer --checkpoint-every 0 >"$work/int.log" 2>&1 &
pid=$!
for _ in $(seq 1 6000); do
  [ -e "$run/vtk/particles_00002.vtp" ] && break
  sleep 0.01
done
kill -INT "$pid" 2>/dev/null || { cat "$work/int.log"; echo "FAIL: the campaign ended before Ctrl-C"; exit 1; }
rc=0; wait "$pid" || rc=$?
[ "$rc" = 2 ] || { cat "$work/int.log"; echo "FAIL: the interrupted campaign exited $rc, expected 2"; exit 1; }
grep -q "interrupted (SIGINT): 1 run(s) in flight kept their checkpoints; continue with: grancal calibrate .* --resume" "$work/int.log" || {
  cat "$work/int.log"; echo "FAIL: no resume command after Ctrl-C"; exit 1; }
[ -s "$run/checkpoint.bin" ] && [ ! -e "$run/summary.json" ] || { cat "$run/run.log"; echo "FAIL: the run did not stop at a checkpoint"; exit 1; }
[ "$(sqlite3 "$out/campaign.sqlite" "SELECT count(*) FROM runs")" = 0 ] || {
  echo "FAIL: the interrupted run was recorded"; exit 1; }
"$grancal" calibrate "$work/campaign.toml" --out "$out" --resume --jobs 1 --no-answer >"$work/int2.log" 2>&1 || {
  cat "$work/int2.log"; echo "FAIL: the resume after Ctrl-C failed"; exit 1; }
grep -q "run 1 continues from the checkpoint" "$work/int2.log" || { cat "$work/int2.log"; echo "FAIL: not continued after Ctrl-C"; exit 1; }
sqlite3 "$out/campaign.sqlite" "$query" >"$work/ctrl-c.txt"
diff "$work/whole.txt" "$work/ctrl-c.txt" || { echo "FAIL: the run continued after Ctrl-C differs from the uninterrupted one"; exit 1; }

# a --checkpoint-every that is not a time is refused before any run
rc=0; "$grancal" calibrate "$work/campaign.toml" --out "$work/bad" --checkpoint-every -1 >"$work/bad.log" 2>&1 || rc=$?
[ "$rc" != 0 ] && grep -q -- "--checkpoint-every" "$work/bad.log" && [ ! -e "$work/bad/campaign.sqlite" ] || {
  cat "$work/bad.log"; echo "FAIL: --checkpoint-every -1 was not refused (exit $rc)"; exit 1; }
echo "PASS: after kill -9 and after Ctrl-C the run went on from its checkpoint, and after a damaged one started afresh, to the uninterrupted record: $(cut -d'|' -f3 "$work/whole.txt") deg"
