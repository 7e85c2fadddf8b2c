# Shared set-up of the validation scripts (sourced, not run): repository paths, the
# packages the comparisons need, a Release build of grancal, machine facts, and helpers
# that time commands and write a script's section of docs/VALIDATION.md.
set -euo pipefail
VAL_REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
VAL_OUT="${GRANCAL_VALIDATION_OUT:-$VAL_REPO/validation/out}"
VAL_DOCS="$VAL_REPO/docs/validation"
# The project's shared reference folder (../shared beside the repository; GRANCAL_SHARED for
# a checkout elsewhere, e.g. a worktree): the LIGGGHTS sugar-drum case and its make_meshes.py.
VAL_SHARED="${GRANCAL_SHARED:-$VAL_REPO/../shared}"
mkdir -p "$VAL_OUT" "$VAL_DOCS"

# Debian packages beyond grancal's own: LIGGGHTS for the side-by-side, gnuplot for plots.
# grancal is built (Release) in GRANCAL_BUILD_DIR, by default build/ as ./run.sh does; an
# existing build folder of another configuration is reused as it is configured.
val_setup() {
  GRANCAL_EXTRA_PACKAGES="liggghts gnuplot-nox python3 openmpi-bin" bash "$VAL_REPO/scripts/deps.sh"
  local build="${GRANCAL_BUILD_DIR:-$VAL_REPO/build}"
  [ -f "$build/CMakeCache.txt" ] || cmake -S "$VAL_REPO" -B "$build" -DCMAKE_BUILD_TYPE=Release -DGRANCAL_BUILD_TESTS=OFF >/dev/null
  grep -q "CMAKE_BUILD_TYPE:STRING=Release" "$build/CMakeCache.txt" || { echo "validation: $build is not a Release build" >&2; exit 2; }
  cmake --build "$build" -j"$(nproc)" --target grancal_cli >/dev/null
  GRANCAL="$build/bin/grancal"
}

# "abc1234" or "abc1234+changes" when the tree differs from the commit.
val_commit() {
  local c
  c="$(git -C "$VAL_REPO" rev-parse --short HEAD)"
  git -C "$VAL_REPO" diff --quiet HEAD -- src apps examples validation || c="$c+changes"
  echo "$c"
}

val_machine() {
  echo "$(nproc) cores ($(lscpu | sed -n 's/^Model name: *//p' | head -1)), $(free -g | awk '/Mem:/{print $2}') GiB"
}

# val_time FILE CMD...: runs CMD, writes its wall time in seconds to FILE.
val_time() {
  local file="$1"; shift
  local t0 t1
  t0=$(date +%s.%N)
  "$@"
  t1=$(date +%s.%N)
  python3 -c "print(f'{$t1 - $t0:.1f}')" > "$file"
}

# val_section NAME FILE: puts FILE between the NAME markers of docs/VALIDATION.md.
val_section() {
  python3 "$VAL_REPO/validation/lib/report.py" section "$VAL_REPO/docs/VALIDATION.md" "$1" "$2"
}

# val_sugar_case DIR [NSEG]: the sugar drum's LIGGGHTS meshes (make_meshes.py of the
# reference case, NSEG segments around, 72 by default: Drum.stl and Glass.stl) in DIR/meshes,
# and next to them a copy of validation/cases/sugar-drum-liggghts.toml, whose mesh paths are
# relative to its folder; prints the copy's path.
val_sugar_case() {
  local dir="$1" nseg="${2:-72}"
  local make="$VAL_SHARED/liggghts-sugar-drum/make_meshes.py"
  [ -f "$make" ] || { echo "validation: $make not found (set GRANCAL_SHARED to the shared folder)" >&2; exit 2; }
  mkdir -p "$dir/meshes"
  python3 "$make" --nseg "$nseg" --outdir "$dir/meshes" >/dev/null
  cp "$VAL_REPO/validation/cases/sugar-drum-liggghts.toml" "$dir/"
  echo "$dir/sugar-drum-liggghts.toml"
}
