#!/usr/bin/env bash
# README command 2: install what is needed, check the formatting (clang-format
# 14, scripts/check-format.sh), build warnings-as-errors, run the whole test
# suite. Set GEOLOC_ASAN=1 to run it under ASan+UBSan as well.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/check-format.sh
cmake --preset release >/dev/null
cmake --build --preset release
ctest --preset release -j2
if [ "${GEOLOC_ASAN:-0}" = "1" ]; then
  cmake --preset asan >/dev/null
  cmake --build --preset asan
  ctest --preset asan -j2
fi
