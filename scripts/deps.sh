#!/usr/bin/env bash
# Installs the Debian 12 packages grancal needs, if any is missing. Run by run.sh and test.sh;
# the validation scripts add theirs with GRANCAL_EXTRA_PACKAGES="liggghts gnuplot-nox ...".
set -euo pipefail
GRANCAL_PACKAGES=(
  g++ cmake make pkg-config
  libfmt-dev nlohmann-json3-dev libtomlplusplus-dev libcli11-dev
  libeigen3-dev libnlopt-cxx-dev libopenmpi-dev openmpi-bin
  libsqlite3-dev sqlite3 libpng-dev zlib1g-dev libgtest-dev libgmock-dev libbenchmark-dev
  python3-vtk9
  libopencv-imgproc-dev libopencv-imgcodecs-dev libopencv-videoio-dev
  chromium
  ${GRANCAL_EXTRA_PACKAGES:-}
)
missing=()
for p in "${GRANCAL_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
# node and npm install the report pages' assets (scripts/assets.sh); a node from elsewhere
# (e.g. NodeSource, which bundles npm) is fine, so these go by the commands.
command -v node >/dev/null || missing+=(nodejs)
command -v npm >/dev/null || missing+=(npm)
if [ ${#missing[@]} -gt 0 ]; then
  echo "grancal: installing missing Debian packages: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -q
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
