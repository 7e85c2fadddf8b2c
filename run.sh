#!/usr/bin/env bash
# Installs missing Debian packages, builds grancal (Release) and runs the main job on the
# built-in default case. Extra arguments are passed to the main job.
set -euo pipefail
cd "$(dirname "$0")"
bash scripts/deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGRANCAL_BUILD_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)" --target grancal_cli
./build/bin/grancal probe "$@"
