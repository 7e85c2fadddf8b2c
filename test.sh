#!/usr/bin/env bash
# Installs missing Debian packages, builds grancal with warnings as errors, runs every
# test through ctest; then builds it again with AddressSanitizer and
# UndefinedBehaviorSanitizer (build-asan/) and runs the unit, fuzz-replay and CLI tests
# under them (docs/RELIABILITY.md). Exits non-zero on any build or test failure.
# GRANCAL_SANITIZE_STAGE=0 ./test.sh skips the sanitizer stage (a quicker local run);
# arguments are passed to the first ctest (e.g. ./test.sh -R Angle).
set -euo pipefail
cd "$(dirname "$0")"
bash scripts/deps.sh
bash scripts/assets.sh
cmake -S . -B build-test -DCMAKE_BUILD_TYPE=Release -DGRANCAL_WERROR=ON -DGRANCAL_BUILD_TESTS=ON >/dev/null
cmake --build build-test -j"$(nproc)"
(cd build-test && ctest --output-on-failure -j"$(nproc)" --timeout 600 "$@")
[ "${GRANCAL_SANITIZE_STAGE:-1}" = 0 ] && exit 0
echo "== sanitizer stage: AddressSanitizer + UndefinedBehaviorSanitizer (build-asan/)"
cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=Release -DGRANCAL_WERROR=ON -DGRANCAL_BUILD_TESTS=ON -DGRANCAL_SANITIZE=ON >/dev/null
cmake --build build-asan -j"$(nproc)"
cd build-asan
# every sanitizer report fails its test, leaks included (LeakSanitizer); the MPI test's
# leak check is off: OpenMPI's start-up leaks in components it loads and unloads, which
# LeakSanitizer cannot name to suppress (its memory errors are still checked)
export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:strict_string_checks=1"
export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
# (cli.photo_of_run is a 2,000-sphere DEM run: 3 min under ASan for code the unit tests cover)
ctest --output-on-failure -j"$(nproc)" --timeout 900 -L "unit|fuzz|cli" -E "^cli\.(calibrate_mpi|photo_of_run)$" "$@"
ASAN_OPTIONS="halt_on_error=1:detect_leaks=0" ctest --output-on-failure --timeout 900 -R "^cli\.calibrate_mpi$"
