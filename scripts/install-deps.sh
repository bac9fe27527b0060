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
  # scripts/fuzz.sh: clang++ 14 builds the libFuzzer targets (fuzz/); libFuzzer's
  # runtime (libclang_rt.fuzzer) is in libclang-rt-14-dev, which clang only recommends
  clang libclang-rt-14-dev
  # tests/cli/exports.sh validates estimate.geojson with its is_valid (run with /usr/bin/python3)
  python3-geojson
)

missing=()
for p in "${PACKAGES[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
