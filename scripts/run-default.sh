#!/usr/bin/env bash
# README command 1: install what is needed, build, and run the main job on the
# bundled default scenario: one rendered flight end to end (render, detect,
# estimate, score), then the paper's Monte Carlo tables (Tables II-V).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake --preset release >/dev/null
cmake --build --preset release --target geoloc
mkdir -p out
./build/release/app/geoloc run scenes/tags/overflight_tags.yaml --out out/run
echo
for maneuver in overflight loiter; do
  ./build/release/app/geoloc montecarlo "scenes/paper/${maneuver}.yaml" \
    --runs 100 --seed 1 --json "out/${maneuver}.json"
  echo
done
