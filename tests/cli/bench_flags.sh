#!/usr/bin/env bash
# `grancal bench` refuses counts out of range (issue #16): no particles, no threads, no steps,
# negative or absurd values give exit 2 and a message naming the flag; a valid tiny bench runs.
# Usage: bash bench_flags.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
for bad in "-n 0" "-n -5" "-n 20000000" "-t 0" "-t -2" "--steps 0" "--steps -3" "--walls wood"; do
  rc=0
  # shellcheck disable=SC2086
  "$grancal" bench $bad --walls analytic >"$work/log" 2>&1 || rc=$?
  [ "$rc" = 2 ] || { cat "$work/log"; echo "FAIL: bench $bad: exit $rc, expected 2"; exit 1; }
  flag=${bad%% *}
  grep -q -- "${flag#-}" "$work/log" || { cat "$work/log"; echo "FAIL: bench $bad: the message does not name $flag"; exit 1; }
  ! grep -q "internal error" "$work/log" || { cat "$work/log"; echo "FAIL: bench $bad: internal error"; exit 1; }
  echo "ok bench $bad: $(head -1 "$work/log")"
done
"$grancal" bench -n 300 -t 1 --steps 20 --walls analytic --json >"$work/ok.json" 2>"$work/ok.log" || {
  cat "$work/ok.log"; echo "FAIL: a valid bench failed"; exit 1; }
python3 -c "import json,sys; r=json.load(open(sys.argv[1])); assert len(r)==1 and r[0]['steps']==20 and r[0]['particle_steps_per_s']>0, r" "$work/ok.json"
echo "ok bench -n 300 -t 1 --steps 20"
