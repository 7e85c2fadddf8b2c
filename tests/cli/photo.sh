#!/usr/bin/env bash
# `grancal photo`: the worked example of docs/PHOTOS.md (a rendered photo of a bed at
# exactly 32 deg) measured within 0.5 deg, its JSON and overlay; bad input refused with the
# file named.
set -euo pipefail
bin="$1"; root="$2"
tmp="$(mktemp -d)"; trap 'rm -rf "$tmp"' EXIT
photo="$root/docs/photos/example_front.jpg"

"$bin" photo "$photo" --json --overlay "$tmp/overlay.png" > "$tmp/out.json"
[ -s "$tmp/overlay.png" ] || { echo "FAIL: no overlay"; exit 1; }
python3 - "$tmp/out.json" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
a = j["angle_deg"]
assert j["schema_version"] == 2 and a["frames"] == 1 and abs(a["mean"] - 32.0) < 0.5, a
assert abs(a["upper"] - 32.0) < 1.5 and abs(a["lower"] - 32.0) < 1.5, a
assert abs(j["chord_angle_deg"]["mean"] - 32.0) < 0.5, j["chord_angle_deg"]
assert j["high_side"] == "right" and j["frames"][0]["status"] == "ok", j["frames"][0]
assert abs(j["drum"]["x_px"] - 268) < 1.5 and abs(j["drum"]["r_px"] - 160) < 1.5, j["drum"]
PY

# the same photo with the drum given, and as two frames (mean of equal frames, s.e. 0)
cp "$photo" "$tmp/a.jpg"; cp "$photo" "$tmp/b.jpg"
"$bin" photo "$tmp/*.jpg" --drum-center 268,204 --drum-radius 160 --json > "$tmp/two.json"
python3 -c "import json,sys; j=json.load(open('$tmp/two.json')); a=j['angle_deg']; assert a['frames']==2 and abs(a['mean']-32)<0.5 and a['stderr']<1e-9 and j['drum']['given'], a"

fail() {  # expects a non-zero exit and the words in stderr
  local words="$1"; shift
  if "$bin" "$@" > "$tmp/o" 2> "$tmp/e"; then echo "FAIL: accepted: $*"; exit 1; fi
  grep -q -- "$words" "$tmp/e" || { echo "FAIL: '$words' not in: $(cat "$tmp/e")"; exit 1; }
}
echo "no picture" > "$tmp/notes.jpg"
fail "notes.jpg" photo "$tmp/notes.jpg"
head -c 9000 "$photo" > "$tmp/cut.jpg"
fail "truncated JPEG" photo "$tmp/cut.jpg"
fail "matches no file" photo "$tmp/*.tif"
head -c 5000 /dev/urandom > "$tmp/junk.avi"
fail "junk.avi" photo --video "$tmp/junk.avi"
fail "give at least one IMAGE" photo
fail "drum-radius" photo "$photo" --drum-center 10,10
echo "cli photo: ok"
