#!/usr/bin/env bash
# A bed that slides on a faceted mesh drum is warned about (the facets grip it; the facet
# angle and the pointer to docs/VALIDATION.md), in the log and in summary.json's warnings;
# the same bed in the analytic drum, and a bed the mesh drum carries, are not.
# The tiny case slides at wall friction 0.02 (wall slip about 0.9, the regime's threshold of
# slipping 0.5); at wall friction 1.0 and wall rolling friction 0.3 the wall carries it (0.3).
# Usage: bash run_facet_warning.sh <grancal> <repo-root>
set -euo pipefail
grancal=$1; root=$2
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
"$grancal" mesh drum --diameter 0.024 --depth 0.012 --segments 36 --axis y -o "$work/drum.stl" >/dev/null
sed 's/^depth_m = 0.012$/depth_m = 0.012\nwalls = "mesh"\n[[drum.mesh]]\nfile = "drum.stl"\nrotates_with_drum = true/' \
  "$root/tests/cli/run/tiny.toml" > "$work/mesh.toml"
grep -q '^walls = "mesh"' "$work/mesh.toml" || { echo "FAIL: could not write the mesh case"; exit 1; }
run() {  # run NAME CASE [--set ...]: a short rotation, log in NAME.log
  local name=$1 case_file=$2; shift 2
  "$grancal" run "$case_file" --out "$work/$name" --threads 1 --quiet --set rotation.duration_s=0.5 "$@" \
    >"$work/$name.log" 2>&1 || { cat "$work/$name.log"; echo "FAIL: run $name failed"; exit 1; }
}
run sliding "$work/mesh.toml" --set materials.pair.particle.wall.mu=0.02
run smooth "$root/tests/cli/run/tiny.toml" --set materials.pair.particle.wall.mu=0.02
run carried "$work/mesh.toml" --set materials.pair.particle.wall.mu=1.0 --set materials.pair.particle.wall.mu_r=0.3
grep -q "the bed slides on the faceted mesh wall" "$work/sliding.log" || {
  cat "$work/sliding.log"; echo "FAIL: no facet warning for a sliding bed"; exit 1; }
for name in smooth carried; do
  ! grep -q "faceted mesh wall" "$work/$name.log" || { cat "$work/$name.log"; echo "FAIL: facet warning in run $name"; exit 1; }
done
python3 - "$work" <<'PY'
import json, sys
d = sys.argv[1]
sliding, smooth, carried = (json.load(open(f"{d}/{n}/summary.json")) for n in ("sliding", "smooth", "carried"))
slip = lambda s: s["features"]["wall_slip"]
assert slip(sliding) >= 0.5 and slip(smooth) >= 0.5, (slip(sliding), slip(smooth))
assert slip(carried) < 0.5, slip(carried)
assert abs(sliding["wall_facet_deg"] - 10.0) < 1e-4 and abs(carried["wall_facet_deg"] - 10.0) < 1e-4  # float32 STL
assert smooth["wall_facet_deg"] is None
assert len(sliding["warnings"]) == 1, sliding["warnings"]
w = sliding["warnings"][0]
for part in (f"wall slip {slip(sliding):.2f}", "(10 deg, about 36 segments)", "docs/VALIDATION.md", "docs/CASE_FILE.md"):
    assert part in w, (part, w)
assert smooth["warnings"] == [] and carried["warnings"] == [], (smooth["warnings"], carried["warnings"])
print(f"wall slip: sliding mesh {slip(sliding):.2f}, smooth {slip(smooth):.2f}, carried mesh {slip(carried):.2f}")
PY
echo "PASS: facet warning for a bed sliding on a faceted mesh, none otherwise"
