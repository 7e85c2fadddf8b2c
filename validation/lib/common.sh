# Shared set-up of the validation scripts (sourced, not run): repository paths, the
# packages the comparisons need, a Release build of grancal, machine facts, and helpers
# that time commands and write a script's section of docs/VALIDATION.md.
set -euo pipefail
VAL_REPO="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
VAL_OUT="${GRANCAL_VALIDATION_OUT:-$VAL_REPO/validation/out}"
VAL_DOCS="$VAL_REPO/docs/validation"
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
