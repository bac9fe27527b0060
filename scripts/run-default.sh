#!/usr/bin/env bash
# README command 1: install what is needed, build, and run the main job on the
# bundled default scenarios (the paper's Section IV, Tables II-V).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target geoloc
mkdir -p out
for maneuver in overflight loiter; do
  ./build/release/app/geoloc montecarlo "scenes/paper/${maneuver}.yaml" \
    --runs 100 --seed 1 --json "out/${maneuver}.json"
  echo
done
