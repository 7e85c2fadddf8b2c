#!/usr/bin/env bash
# Bad campaigns are refused before any run, with the existing database untouched:
# an unknown parameter key (checked against the base case), a database of another
# campaign passed to --resume, an existing database without --resume.
# Usage: bash calibrate_refuse.sh <grancal> <repo-root>
set -uo pipefail
grancal=$1; root=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
fail() { echo "FAIL: $*"; exit 1; }

# 1. unknown key in a drum campaign on the real quick case
sed -e 's|^base_case = .*|base_case = "'"$root"'/examples/quick-drum.toml"|' \
    -e 's|^key = "materials.pair.particle.particle.mu"|key = "materials.pair.particle.particle.mu_sliding"|' \
    "$root/examples/quick-calibration.toml" >"$work/unknown.toml"
grep -q mu_sliding "$work/unknown.toml" || fail "test setup: the key was not replaced"
"$grancal" calibrate "$work/unknown.toml" --out "$work/u" >"$work/log" 2>&1
rc=$?
[ $rc = 2 ] || { cat "$work/log"; fail "unknown key: expected exit 2, got $rc"; }
grep -q "mu_sliding" "$work/log" || { cat "$work/log"; fail "the error does not name the key"; }
[ ! -e "$work/u/campaign.sqlite" ] && [ ! -e "$work/u/runs" ] || fail "something ran or a database was created"

# 2. --resume with a database of another campaign
synthetic=$root/tests/cli/calibrate/synthetic.toml
sed -e 's|duration_s = .*|duration_s = [0.0, 0.01]|' "$synthetic" >"$work/a.toml"
"$grancal" calibrate "$work/a.toml" --out "$work/a" --no-answer >"$work/log" 2>&1 || { cat "$work/log"; fail "campaign a failed"; }
sed -e 's|0.08\*rpm|0.09*rpm|' "$work/a.toml" >"$work/b.toml"
sum=$(md5sum <"$work/a/campaign.sqlite")
"$grancal" calibrate "$work/b.toml" --out "$work/a" --resume >"$work/log" 2>&1
rc=$?
[ $rc = 2 ] || { cat "$work/log"; fail "other campaign's database: expected exit 2, got $rc"; }
grep -q "another campaign" "$work/log" || { cat "$work/log"; fail "no clear message"; }
[ "$(md5sum <"$work/a/campaign.sqlite")" = "$sum" ] || fail "the database was modified"

# 3. an existing database without --resume
"$grancal" calibrate "$work/a.toml" --out "$work/a" >"$work/log" 2>&1
rc=$?
[ $rc = 2 ] && grep -q -- "--resume" "$work/log" || { cat "$work/log"; fail "existing database: expected a refusal"; }
[ "$(md5sum <"$work/a/campaign.sqlite")" = "$sum" ] || fail "the database was modified"
echo "PASS: refused before any run, databases untouched"
