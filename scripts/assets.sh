#!/usr/bin/env bash
# Installs the report pages' front-end assets from package-lock.json (Vega, Vega-Lite,
# vega-embed; playwright-core for the browser test) into node_modules/ with `npm ci`, if
# they are missing or older than the lockfile. Run by run.sh and test.sh after deps.sh;
# CMake inlines the minified scripts into the grancal library (docs/REPORTS.md).
set -euo pipefail
cd "$(dirname "$0")/.."
stamp=node_modules/.package-lock.json
if [ -f "$stamp" ] && [ "$stamp" -nt package-lock.json ] && [ -f node_modules/vega/build/vega.min.js ]; then
  exit 0
fi
echo "grancal: installing the report assets (npm ci, pinned by package-lock.json)"
npm ci --no-audit --no-fund --loglevel=error
