#!/usr/bin/env bash
# Installs missing Debian packages, builds grancal with warnings as errors, runs every
# test through ctest. Exits non-zero on any build or test failure.
set -euo pipefail
cd "$(dirname "$0")"
bash scripts/deps.sh
bash scripts/assets.sh
cmake -S . -B build-test -DCMAKE_BUILD_TYPE=Release -DGRANCAL_WERROR=ON -DGRANCAL_BUILD_TESTS=ON >/dev/null
cmake --build build-test -j"$(nproc)"
cd build-test
ctest --output-on-failure -j"$(nproc)" --timeout 600 "$@"
