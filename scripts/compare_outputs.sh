#!/usr/bin/env bash
# Runs every command of geoloc on the bundled scenarios and writes what each
# printed and wrote under OUT, so that two builds can be compared byte for
# byte (a refactoring must change none of it):
#
#   bash scripts/compare_outputs.sh run  GEOLOC_BINARY OUT   # write a set
#   bash scripts/compare_outputs.sh diff OUT_A OUT_B         # compare two sets
#
# `diff` ignores only what names the build (source_revision, the version
# line, a run's timing lines) and lists every other difference; it exits 1
# when there is one. Covered: run (rendered and synthetic; with --save-frames
# and --export-dataset, and with neither; Embree and OSMesa), estimate (the bundled dataset and
# the export), montecarlo (synthetic and rendered), sweep, budget, render,
# check, scenario check. Small sizes (few runs, frames) keep it to minutes.
set -euo pipefail
cd "$(dirname "$0")/.."

run_set() {
  local geoloc out final
  geoloc="$(realpath "$1")"
  final="$2"
  # Every set is written at the same path, so that the paths the outputs
  # name agree, then moved to where it was asked for.
  out=build/compare/current
  rm -rf "$out" "$final"
  mkdir -p "$out"
  local log="$out/stdout"
  mkdir -p "$log"
  step() {  # step NAME COMMAND...: its stdout, stderr and exit code under $log
    local name="$1"
    shift
    local rc=0
    "$@" >"$log/$name.out" 2>"$log/$name.err" || rc=$?
    echo "$rc" >"$log/$name.rc"
    echo "compare_outputs: $name rc $rc"
  }
  step run_rendered "$geoloc" run scenes/tags/overflight_tags.yaml --out "$out/run_rendered" \
    --save-frames --export-dataset "$out/export"
  step run_windows "$geoloc" run scenes/tags/waypoints_tags.yaml --out "$out/run_windows"
  step run_osmesa "$geoloc" run scenes/tags/gimbal_tags.yaml --out "$out/run_osmesa" \
    --set renderer=osmesa
  step run_synthetic "$geoloc" run scenes/paper/loiter.yaml --out "$out/run_synthetic"
  step run_targets "$geoloc" run scenes/tags/targets_tags.yaml --mode synthetic \
    --out "$out/run_targets" --expect 'paper.horizontal_error_m < 100' --junit "$out/junit.xml"
  step run_terrain "$geoloc" run scenes/tags/terrain_tags.yaml --mode synthetic \
    --out "$out/run_terrain"
  step estimate_bundled "$geoloc" estimate scenes/datasets/overflight-small \
    --out "$out/estimate_bundled"
  step estimate_export "$geoloc" estimate "$out/export" --out "$out/estimate_export"
  step mc_overflight "$geoloc" montecarlo scenes/paper/overflight.yaml --runs 20 \
    --json "$out/mc_overflight.json" --csv "$out/mc_overflight.csv"
  step mc_gimbal "$geoloc" montecarlo scenes/tags/gimbal_tags.yaml --mode synthetic --runs 10 \
    --json "$out/mc_gimbal.json"
  step mc_rendered "$geoloc" montecarlo scenes/tags/overflight_tags.yaml --mode rendered \
    --runs 2 --json "$out/mc_rendered.json"
  step sweep "$geoloc" sweep scenes/paper/overflight.yaml --vary sensors.sigma_px=0.5,2 \
    --runs 10 --out "$out/sweep"
  step sweep_rendered "$geoloc" sweep scenes/tags/overflight_tags.yaml --mode rendered \
    --vary sensors.sigma_px=1 --runs 1 --out "$out/sweep_rendered"
  step budget "$geoloc" budget scenes/paper/loiter.yaml --runs 10 --out "$out/budget"
  step render "$geoloc" render scenes/tags/overflight_tags.yaml --out "$out/render" \
    --frames 0:3
  step check "$geoloc" check --json "$out/check.json"
  for s in scenes/tags/*.yaml scenes/paper/*.yaml; do
    step "scenario_check_$(basename "$s" .yaml)" "$geoloc" scenario check "$s"
  done
  mkdir -p "$(dirname "$final")"
  mv "$out" "$final"
}

# Removes what names the build or the clock from a copy of a set.
normalize() {
  local dir="$1"
  find "$dir" -type f \( -name '*.json' -o -name '*.md' -o -name '*.html' -o -name '*.xml' \
    -o -name '*.yaml' -o -name '*.out' -o -name '*.err' -o -name '*.csv' -o -name '*.kml' \
    -o -name '*.geojson' -o -name '*.txt' \) -print0 |
    xargs -0 -r sed -i -E \
      -e 's/("source_revision": ?)"[^"]*"/\1"REV"/g' \
      -e 's/(source_revision[^A-Za-z0-9]{1,12})[0-9a-f]{7,40}(-dirty)?/\1REV/g' \
      -e 's/geoloc [0-9]+\.[0-9]+\.[0-9]+ \([^)]*\)/geoloc VERSION (REV)/g' \
      -e 's/[0-9]+(\.[0-9]+)?(e[+-]?[0-9]+)? frames\/s/N frames\/s/g' \
      -e 's/ in [0-9]+(\.[0-9]+)?(e-?[0-9]+)? ?s\b/ in T s/g' \
      -e 's/render [0-9.]+ ms \(overlapped; waited [0-9.]+ ms\), detect [0-9.]+ ms/render T/g' \
      -e 's/"(wall|elapsed|seconds|duration)[a-z_]*": ?[0-9.e+-]+/"\1": T/g' \
      -e 's/[0-9.]+ (runs|frames)\/s/N \1\/s/g' \
      -e '/about [0-9]+ s left/d' \
      -e 's/\([0-9.e-]+ s\)/(T s)/g' \
      -e 's/[0-9]+(\.[0-9]+)? ms\b/T ms/g' \
      -e 's/, [0-9]+(\.[0-9]+)? s$/, T s/' \
      -e 's/"[a-z_]*per_second": ?[0-9.e+-]+/"per_second": T/g' \
      -e 's/(source_revision" value=")[^"]*"/\1REV"/g'
}

diff_sets() {
  local a="$1" b="$2" tmp
  tmp="$(mktemp -d)"
  cp -r "$a" "$tmp/a"
  cp -r "$b" "$tmp/b"
  normalize "$tmp/a"
  normalize "$tmp/b"
  local rc=0
  diff -rq "$tmp/a" "$tmp/b" || rc=1
  if [ "$rc" -ne 0 ]; then
    diff -r "$tmp/a" "$tmp/b" | grep -av '^Binary' | head -80 || true
  fi
  rm -rf "$tmp"
  if [ "$rc" -eq 0 ]; then echo "compare_outputs: identical"; fi
  return "$rc"
}

case "${1:-}" in
  run) run_set "$2" "$3" ;;
  diff) diff_sets "$2" "$3" ;;
  *)
    echo "usage: bash scripts/compare_outputs.sh run GEOLOC OUT | diff OUT_A OUT_B" >&2
    exit 2
    ;;
esac
