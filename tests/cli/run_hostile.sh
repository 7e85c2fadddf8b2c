#!/usr/bin/env bash
# Hostile input to `grancal run` (issue #16), as a careless user or a damaged disk gives it:
# run folders are never damaged (a fresh run into a run's folder refuses, --force clears the
# old outputs first, a failing run leaves the folder as it found it), contradictory or
# out-of-range flags are refused, a damaged checkpoint is refused on --resume, a run that
# loses every particle exits 1, and no message is an "internal error".
# Usage: bash run_hostile.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
tiny=$root/tests/cli/run/tiny.toml
quick=(--threads 1 --quiet --set settling.max_time_s=0.03 --set rotation.duration_s=0.02)

fail() { echo "FAIL: $*"; exit 1; }
# expect RC NAME PATTERN -- command...: exit code RC, output matching PATTERN, no internal error
expect() {
  local want=$1 name=$2 pattern=$3; shift 4
  local rc=0
  "$@" >"$work/$name.log" 2>&1 || rc=$?
  [ "$rc" = "$want" ] || { cat "$work/$name.log"; fail "$name: exit $rc, expected $want"; }
  grep -Eq -- "$pattern" "$work/$name.log" || { cat "$work/$name.log"; fail "$name: message does not match '$pattern'"; }
  ! grep -q "internal error" "$work/$name.log" || { cat "$work/$name.log"; fail "$name: internal error"; }
  echo "ok $name: $(grep -E -- "$pattern" "$work/$name.log" | head -1)"
}
listing() { (cd "$1" && find . -type f -print0 | sort -z | xargs -0 sha256sum); }

# --- run folders -------------------------------------------------------------------------
"$grancal" run "$tiny" --out "$work/done" --settle-only "${quick[@]}" >"$work/done.log" 2>&1 || {
  cat "$work/done.log"; fail "the settle-only run failed"; }
listing "$work/done" >"$work/done.before"
# a fresh run into a finished run's folder refuses and changes nothing (it overwrote case.toml)
expect 2 into-finished "holds a run .*--force" -- "$grancal" run "$tiny" --out "$work/done" "${quick[@]}" \
  --set materials.pair.particle.particle.mu=0.3
listing "$work/done" | cmp -s - "$work/done.before" || fail "the refused run changed the finished folder"

# an interrupted run's folder: its checkpoint is kept, --resume is suggested
mkdir -p "$work/interrupted"
cp "$work/done/case.toml" "$work/interrupted/"
echo "not really a checkpoint" >"$work/interrupted/checkpoint.bin"
expect 2 into-interrupted "interrupted run.*--resume" -- "$grancal" run "$tiny" --out "$work/interrupted" "${quick[@]}"
[ -s "$work/interrupted/checkpoint.bin" ] || fail "the checkpoint of the interrupted run was deleted"
# ... and a damaged checkpoint is refused on --resume, not followed
expect 2 resume-garbage "checkpoint" -- "$grancal" run --resume "$work/interrupted" --threads 1 --quiet
[ -s "$work/interrupted/checkpoint.bin" ] || fail "a refused --resume deleted the checkpoint"

# --force clears the old outputs first: no stale frame stays beside the new ones
mkdir -p "$work/done/vtk"; echo stale >"$work/done/vtk/particles_00042.vtp"; echo mine >"$work/done/notes.txt"
"$grancal" run "$tiny" --out "$work/done" --settle-only --force "${quick[@]}" >"$work/force.log" 2>&1 || {
  cat "$work/force.log"; fail "--force run failed"; }
[ ! -e "$work/done/vtk/particles_00042.vtp" ] || fail "--force left a stale frame of the old run"
[ -s "$work/done/settled_bed.bin" ] || fail "--force run wrote no bed"
[ "$(cat "$work/done/notes.txt")" = mine ] || fail "--force deleted a file that is not a run output"

# a failing run leaves the folder it found: a new folder is removed, a user's folder keeps its files
expect 2 fail-new "no particle|not a grancal settled bed" -- "$grancal" run "$tiny" --out "$work/new" \
  --from-bed "$work/interrupted/checkpoint.bin" "${quick[@]}"
[ ! -e "$work/new" ] || fail "a failed run left the folder it created: $(ls "$work/new")"
mkdir -p "$work/mine"; echo keep >"$work/mine/notes.txt"
expect 2 fail-existing "not a grancal settled bed" -- "$grancal" run "$tiny" --out "$work/mine" \
  --from-bed "$work/interrupted/checkpoint.bin" "${quick[@]}"
[ "$(ls "$work/mine")" = notes.txt ] || fail "a failed run left files in the user's folder: $(ls "$work/mine")"
echo "a file" >"$work/afile"
expect 2 out-is-file "is a file, not a folder" -- "$grancal" run "$tiny" --out "$work/afile" "${quick[@]}"
expect 2 bed-is-folder "is a folder" -- "$grancal" run "$tiny" --out "$work/bf" --from-bed "$work/mine" "${quick[@]}"

# --- flags that were accepted and ignored ---------------------------------------------------
expect 2 threads "--threads -3" -- "$grancal" run "$tiny" --out "$work/t" --threads -3 --quiet
expect 2 settle-and-bed "--settle-only and --from-bed" -- "$grancal" run "$tiny" --out "$work/sb" --settle-only \
  --from-bed "$work/done/settled_bed.bin" --quiet
expect 2 early-stop-nan "--early-stop-stderr nan" -- "$grancal" run "$tiny" --out "$work/es" --early-stop-stderr nan --quiet
expect 2 checkpoint-every "--checkpoint-every -1" -- "$grancal" run "$tiny" --out "$work/ce" --checkpoint-every -1 --quiet
expect 2 resume-set "--set with --resume" -- "$grancal" run --resume "$work/interrupted" --set rotation.speed_rpm=20 --quiet
expect 2 set-trailing "has text after its value" -- "$grancal" run "$tiny" --out "$work/st" --quiet \
  --set "rotation.speed_rpm=20 # was 50"
expect 2 analyze-rpm "invalid --rpm = -30" -- "$grancal" analyze "$work/done" --rpm -30
expect 2 analyze-exclude "invalid --exclude-wall-fraction = 0.47.*\\[0, 0.45\\]" -- "$grancal" analyze "$work/done" \
  --exclude-wall-fraction 0.47
expect 2 photo-exclude "invalid --exclude-wall-fraction = 0.47.*\\[0, 0.45\\]" -- "$grancal" photo "$work/no.png" \
  --exclude-wall-fraction 0.47
# --- budgets ------------------------------------------------------------------------------
expect 2 steps "timesteps .*more than the limit.*--force" -- "$grancal" run "$tiny" --out "$work/long" --quiet \
  --set rotation.duration_s=1e5
[ ! -e "$work/long" ] || fail "the refused run made its folder"

# --- a run that loses every particle fails (exit 1) ---------------------------------------------
# a LIGGGHTS bed whose particles move at 1e300 m/s: they blow up and leave in the first steps
cat >"$work/flying.dump" <<'DUMP'
ITEM: TIMESTEP
0
ITEM: NUMBER OF ATOMS
2
ITEM: BOX BOUNDS ff ff ff
-0.012 0.012
-0.006 0.006
-0.012 0.012
ITEM: ATOMS id type x y z vx vy vz radius
1 1 0.0 0.0 -0.009 1e300 0 0 0.001
2 1 0.003 0.0 -0.009 0 0 -1e300 0.001
DUMP
expect 1 all-lost "lost every particle" -- "$grancal" run "$tiny" --out "$work/lost" --from-bed "$work/flying.dump" \
  --threads 1 --quiet --set rotation.duration_s=0.01 --set output.vtk_interval_s=0
echo "PASS: hostile input refused, run folders kept"
