#!/usr/bin/env bash
# Installs missing Debian packages, builds grancal (Release) and runs the main job on the
# built-in default case: the thesis's 850 um sugar in its 48 mm drum at 30 rpm
# (examples/sugar-drum.toml), printing the summary, the angle of repose and the snapshot.
# Extra arguments go to `grancal run` (e.g. --set rotation.speed_rpm=50, --threads 1).
# Run again, it replaces the earlier run in runs/sugar-drum (--force); after a Ctrl-C it
# resumes the interrupted run from its checkpoint instead.
set -euo pipefail
cd "$(dirname "$0")"
bash scripts/deps.sh
bash scripts/assets.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DGRANCAL_BUILD_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)" --target grancal_cli
if [ -f runs/sugar-drum/checkpoint.bin ]; then
  exec ./build/bin/grancal run --resume runs/sugar-drum "$@"
fi
exec ./build/bin/grancal run examples/sugar-drum.toml --out runs/sugar-drum --force "$@"
