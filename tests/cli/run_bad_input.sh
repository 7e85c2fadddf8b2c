#!/usr/bin/env bash
# Bad input to `grancal run` exits 2 with file:line before any simulation work: a parse error,
# a fill that does not fit the drum, a speed above the critical speed without the flag, a
# timestep refused by the engine's checks, a missing mesh file.
# Usage: bash run_bad_input.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
tiny=$root/tests/cli/run/tiny.toml

# expect_refusal NAME FILE PATTERN [--set ...]: exit 2, message matching PATTERN, no run output
expect_refusal() {
  local name=$1 file=$2 pattern=$3; shift 3
  local rc=0 t0 t1
  t0=$(date +%s.%N)
  "$grancal" run "$file" --out "$work/out-$name" --threads 1 --quiet "$@" >"$work/$name.log" 2>&1 || rc=$?
  t1=$(date +%s.%N)
  [ "$rc" = 2 ] || { cat "$work/$name.log"; echo "FAIL: $name: exit $rc, expected 2"; exit 1; }
  grep -Eq "$pattern" "$work/$name.log" || { cat "$work/$name.log"; echo "FAIL: $name: message does not match '$pattern'"; exit 1; }
  for f in summary.json series.csv checkpoint.bin vtk; do
    [ ! -e "$work/out-$name/$f" ] || { echo "FAIL: $name: wrote $f before refusing"; exit 1; }
  done
  python3 -c "import sys; sys.exit(0 if $t1 - $t0 < 5 else 1)" || { echo "FAIL: $name: took $(python3 -c "print($t1 - $t0)") s to refuse"; exit 1; }
  echo "ok $name: $(grep -E "$pattern" "$work/$name.log" | head -1)"
}

# line numbers in tiny.toml: 9 depth_m, 36 fill_fraction, 39 speed_rpm,
# 42 [timestep] / 43 its rule; the mesh entry's file key lands on line 12
sed '9s/^depth_m = 0.012$/depth_mm = 0.012/' "$tiny" >"$work/typo.toml"
expect_refusal parse "$work/typo.toml" "typo\.toml:9:[0-9]+: unknown key 'drum.depth_mm' .*did you mean 'drum.depth_m'"

sed 's/^fill_fraction = 0.3$/particle_count = 5000/' "$tiny" >"$work/overfull.toml"
expect_refusal overfull "$work/overfull.toml" "overfull\.toml:36(:[0-9]+)?: .*does not fit the drum"

sed 's/^speed_rpm = 50$/speed_rpm = 300/' "$tiny" >"$work/fast.toml"
expect_refusal supercritical "$work/fast.toml" "fast\.toml:39(:[0-9]+)?: .*critical"
"$grancal" run "$work/fast.toml" --out "$work/fast-ok" --quiet --set rotation.allow_supercritical=true \
  --set rotation.duration_s=0.01 --set timestep.rayleigh_fraction=0.15 --settle-only >"$work/fast-ok.log" 2>&1 || {
  cat "$work/fast-ok.log"; echo "FAIL: allow_supercritical = true was still refused"; exit 1; }

sed 's/^rayleigh_fraction = 0.2$/dt_s = 5e-4/' "$tiny" >"$work/dt.toml"
expect_refusal timestep "$work/dt.toml" "dt\.toml:43(:[0-9]+)?: .*Rayleigh"

sed 's/^depth_m = 0.012$/depth_m = 0.012\nwalls = "mesh"\n[[drum.mesh]]\nfile = "no-such-drum.stl"\nrotates_with_drum = true/' \
  "$tiny" >"$work/mesh.toml"
expect_refusal mesh "$work/mesh.toml" "mesh\.toml:12(:[0-9]+)?: mesh file not found"

expect_refusal override "$tiny" "speed_rpmm.*did you mean" --set rotation.speed_rpmm=20
echo "PASS: bad input refused with file:line before any work"
