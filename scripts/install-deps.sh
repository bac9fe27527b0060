#!/usr/bin/env bash
# Installs the Debian 12 packages Geoloc builds against. Idempotent: packages
# already installed are skipped, and nothing is downloaded when all are there.
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config
  clang-format                            # clang-format 14: scripts/check-format.sh, .clang-format
  libembree-dev libtbb-dev libosmesa6-dev
  libopenimageio-dev openimageio-tools   # OIIO's CMake config names the tools
  libapriltag-dev libopencv-dev libeigen3-dev
  libtinygltf-dev nlohmann-json3-dev      # tiny_gltf.h includes nlohmann/json.hpp
  libgeographiclib-dev libyaml-cpp-dev libcli11-dev libceres-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  zlib1g-dev                              # crc32 of the study journal's records
  libgdal-dev                             # heightmap terrains: 16-bit PNG/TIFF and GeoTIFF (GDAL)
  # studies over MPI ranks (geoloc_distributed, docs/distributed.md): mpirun and the
  # headers/libraries CMake's find_package(MPI) finds; without them geoloc runs studies in one process
  openmpi-bin libopenmpi-dev
  # scripts/fuzz.sh: clang++ 14 builds the libFuzzer targets (fuzz/); libFuzzer's
  # runtime (libclang_rt.fuzzer) is in libclang-rt-14-dev, which clang only recommends
  clang libclang-rt-14-dev
  # tests/cli/exports.sh validates estimate.geojson with its is_valid (run with /usr/bin/python3)
  python3-geojson
  # tests/cli/report.sh opens report.html in headless Chromium (web/check_report.mjs)
  chromium
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

# npm (with Node.js) installs web/'s packages; a newer Node.js already on
# the machine is kept.
if ! command -v npm >/dev/null 2>&1; then missing+=(npm); fi

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
else
  echo "install-deps: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

# The JavaScript of report.html (Vega, Vega-Lite, vega-embed; the build
# embeds their .min.js) and playwright-core for its browser test, at the
# versions web/package-lock.json pins. Skipped when web/node_modules was
# installed from this very lock file (its checksum is kept beside it).
web="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)/web"
stamp="$web/node_modules/.geoloc-package-lock.sha256"
if [ -f "$stamp" ] && [ "$(sha256sum <"$web/package-lock.json")" = "$(cat "$stamp")" ]; then
  echo "install-deps: web/node_modules matches web/package-lock.json"
else
  echo "install-deps: npm ci in $web"
  npm ci --prefix "$web" --no-audit --no-fund
  sha256sum <"$web/package-lock.json" >"$stamp"
fi
