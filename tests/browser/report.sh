#!/usr/bin/env bash
# Browser test of the report pages (ctest label "browser"): makes a short run, a small
# synthetic campaign and the bad-input folders, writes their pages with grancal, then opens
# them in headless Chromium (Debian's /usr/bin/chromium) driven by playwright-core from
# node_modules/ (scripts/assets.sh): report_test.mjs checks them and writes screenshots.
# Usage: bash report.sh <grancal> <repo-root> <output folder for the screenshots>
set -euo pipefail
grancal=$1; root=$2; shots=$3
fail() { echo "FAIL: $*"; exit 1; }
command -v node >/dev/null || fail "node is missing (bash scripts/deps.sh installs nodejs)"
[ -x /usr/bin/chromium ] || fail "/usr/bin/chromium is missing (bash scripts/deps.sh installs the chromium package)"
[ -f "$root/node_modules/playwright-core/package.json" ] || fail "node_modules/ lacks playwright-core: run bash scripts/assets.sh (npm ci)"
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
mkdir -p "$shots"

# a short run: grancal run writes its page at the end
"$grancal" run "$root/tests/cli/run/tiny.toml" --out "$work/run" --threads 2 --quiet >"$work/run.log" 2>&1 || {
  cat "$work/run.log"; fail "grancal run failed"; }
[ -s "$work/run/report.html" ] || fail "grancal run wrote no report.html"

# a small synthetic campaign: grancal calibrate rewrites its page as runs finish
rc=0
"$grancal" calibrate "$root/tests/browser/campaign.toml" --out "$work/campaign" --jobs 2 --quiet >"$work/cal.log" 2>&1 || rc=$?
[ $rc -eq 1 ] || { cat "$work/cal.log"; fail "calibrate: exit $rc, expected 1 (one set fails on purpose)"; }
[ -s "$work/campaign/report.html" ] || fail "grancal calibrate wrote no report.html"
grep -q 'http-equiv="refresh"' "$work/campaign/report.html" && fail "the finished campaign's page still reloads itself"

# bad input: a folder that is neither a run nor a campaign is refused with a clear error
mkdir "$work/empty"
if "$grancal" report "$work/empty" >"$work/empty.log" 2>&1; then fail "grancal report accepted an empty folder"; fi
grep -q "neither a run folder" "$work/empty.log" || { cat "$work/empty.log"; fail "unclear error for an empty folder"; }
[ ! -e "$work/empty/report.html" ] || fail "a page was written for an empty folder"

# an interrupted run (a checkpoint, no summary) and a run that failed before its summary
mkdir "$work/interrupted" "$work/failed"
cp "$work/run/series.csv" "$work/run/case.toml" "$work/interrupted/"
echo "not a checkpoint, only its name matters here" >"$work/interrupted/checkpoint.bin"
cp "$work/run/case.toml" "$work/failed/"
printf 'time_s,kinetic_translational_j\n0,1\n0.01,oops,3\n' >"$work/failed/series.csv"   # a broken row
"$grancal" report "$work/interrupted" >/dev/null || fail "no page for an interrupted run"
"$grancal" report "$work/failed" >/dev/null || fail "no page for a failed run"

# a campaign whose every run fails: calibrate fails, the page says so
sed 's/^fail_when = .*/fail_when = "1"/' "$root/tests/browser/campaign.toml" >"$work/all-fail.toml"
if "$grancal" calibrate "$work/all-fail.toml" --out "$work/nothing" --jobs 2 --quiet >"$work/nothing.log" 2>&1; then
  fail "a campaign without a successful run succeeded"; fi
[ -s "$work/nothing/report.html" ] || { cat "$work/nothing.log"; fail "no page for a campaign without a finished run"; }

cd "$root" && node tests/browser/report_test.mjs "$work" "$shots"
