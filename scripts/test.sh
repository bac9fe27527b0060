#!/usr/bin/env bash
# README command 2: install what is needed, check the formatting (clang-format
# 14, scripts/check-format.sh), build warnings-as-errors, run the whole test
# suite. Set GEOLOC_ASAN=1 to run it under ASan+UBSan as well. Each phase's
# wall time is printed ("test.sh: <phase> N s") and summed at the end.
set -euo pipefail
cd "$(dirname "$0")/.."
phases=()
phase() {  # phase NAME COMMAND...: runs COMMAND, records its wall time
  local name="$1" start
  shift
  start=$(date +%s)
  "$@"
  phases+=("$(printf '%-16s %5d s' "$name" $(($(date +%s) - start)))")
  echo "test.sh: ${phases[-1]}"
}
phase deps bash scripts/install-deps.sh
phase format bash scripts/check-format.sh
cmake --preset release >/dev/null
phase release-build cmake --build --preset release
phase release-tests ctest --preset release -j2
if [ "${GEOLOC_ASAN:-0}" = "1" ]; then
  cmake --preset asan >/dev/null
  phase asan-build cmake --build --preset asan
  phase asan-tests ctest --preset asan -j2
fi
echo "test.sh: phases (load average now: $(cut -d' ' -f1-3 /proc/loadavg))"
printf '  %s\n' "${phases[@]}"
