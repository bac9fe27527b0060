#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, in the "asan" preset's tree: clang++,
# ASan+UBSan; after `GEOLOC_ASAN=1 bash scripts/test.sh` they are already
# built) and runs each for SECONDS (default 30) on a working copy of its seed
# corpus, as many targets at a time as there are cores (FUZZ_JOBS overrides).
#   bash scripts/fuzz.sh          # CI: 30 s a target
#   bash scripts/fuzz.sh 600      # a long session
# Prints each target's executions and coverage; exits 1 when any target
# crashed, hung (-timeout), ran out of memory (-rss_limit_mb) or failed to run.
# Crash artifacts: build/fuzz/artifacts/<target>-{crash,timeout,oom,leak}-<sha1>
# (docs/testing.md says how to reproduce one). Nothing is written into the
# repository: the working corpora grow under build/fuzz/corpus/ and are kept
# between runs, so a later session starts where the last one stopped.
set -euo pipefail
cd "$(dirname "$0")/.."

SECONDS_PER_TARGET="${1:-30}"
if ! [[ "$SECONDS_PER_TARGET" =~ ^[0-9]+$ ]] || [ "$SECONDS_PER_TARGET" -lt 1 ]; then
  echo "usage: bash scripts/fuzz.sh [SECONDS_PER_TARGET]  (a whole number >= 1; default 30)" >&2
  exit 2
fi

bash scripts/install-deps.sh
build_start=$(date +%s)
cmake --preset asan >/dev/null
cmake --build --preset asan --target geoloc_fuzz   # the five targets and the libraries they link, -j2
echo "fuzz: built in $(( $(date +%s) - build_start )) s"

BIN=build/asan/fuzz
WORK=build/fuzz/corpus        # working corpora (seeds + what the fuzzer adds)
ARTIFACTS=build/fuzz/artifacts
LOGS=build/fuzz/logs
mkdir -p "$WORK" "$ARTIFACTS" "$LOGS"
# The gltf, texture and heightmap targets write their input to a private temporary file
# under $TMPDIR (fuzz/fuzz_util.cpp); keep those out of /tmp.
export TMPDIR="$PWD/build/fuzz/tmp"
rm -rf "$TMPDIR"
mkdir -p "$TMPDIR"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}"
export LSAN_OPTIONS="${LSAN_OPTIONS:-suppressions=$PWD/fuzz/lsan_suppressions.txt}"

# target, seed corpus, dictionary, -max_len (bytes; the largest seed is about
# 2.5 KB), extra ASAN_OPTIONS. The gltf and texture targets take full malloc
# stacks so that the OpenImageIO leak in fuzz/lsan_suppressions.txt can be
# matched (image decoding dominates there; the scenario target would run 6x slower).
TARGETS=(
  "scenario_loader_fuzz scenario yaml.dict 8192 -"
  "gltf_fuzz gltf gltf.dict 8192 fast_unwind_on_malloc=0"
  "texture_fuzz texture texture.dict 4096 fast_unwind_on_malloc=0"
  "heightmap_fuzz heightmap heightmap.dict 8192 -"
  "dataset_fuzz dataset dataset.dict 16384 -"
)

# fuzz_one ENTRY: runs one target; its summary line goes to $LOGS/<target>.summary
# and its exit status to $LOGS/<target>.rc.
fuzz_one() {
  local target seeds dict max_len asan_extra
  read -r target seeds dict max_len asan_extra <<<"$1"
  local asan_options="${ASAN_OPTIONS:-}"
  if [ "$asan_extra" != "-" ]; then asan_options="${asan_options:+$asan_options:}$asan_extra"; fi
  local corpus="$WORK/$seeds"
  mkdir -p "$corpus"
  cp -n fuzz/corpus/"$seeds"/* "$corpus"/ 2>/dev/null || true   # seeds; keeps earlier finds
  local log="$LOGS/$target.log"
  echo "fuzz: $target for ${SECONDS_PER_TARGET} s (corpus $corpus, log $log)"
  local rc=0
  ASAN_OPTIONS="$asan_options" "$BIN/$target" "$corpus" \
      -dict="fuzz/$dict" -max_len="$max_len" \
      -max_total_time="$SECONDS_PER_TARGET" -timeout=10 -rss_limit_mb=2048 \
      -print_final_stats=1 -artifact_prefix="$ARTIFACTS/$target-" \
      >"$log" 2>&1 || rc=$?
  local execs cov ft
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | tail -1 | grep -o '[0-9]*$' || true)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2 || true)
  ft=$(grep -oE ' ft: [0-9]+' "$log" | tail -1 | cut -d' ' -f3 || true)
  if [ -z "$execs" ]; then   # stopped before the final stats: the last status line
    execs=$(grep -oE '^#[0-9]+' "$log" | tail -1 | tr -d '#' || true)
  fi
  local line
  line=$(printf '%-22s executions %-10s cov %-6s ft %-6s' "$target" "${execs:-?}" "${cov:-?}" "${ft:-?}")
  if [ "$rc" -ne 0 ]; then
    local what artifact
    what=$(grep -m1 -E '==[0-9]+==ERROR|ERROR: libFuzzer|runtime error:|SUMMARY:' "$log" || true)
    artifact=$(grep -o "Test unit written to [^ ]*" "$log" | tail -1 | sed 's/Test unit written to //' || true)
    line="$line FAILED (exit $rc): ${what:-see $log}${artifact:+; artifact $artifact}"
  else
    line="$line ok"
  fi
  echo "$line" >"$LOGS/$target.summary"
  echo "$rc" >"$LOGS/$target.rc"
}

# The targets run FUZZ_JOBS at a time (default: one a core): each is one
# libFuzzer process on one core, so each still fuzzes for SECONDS_PER_TARGET,
# and on 2 cores the five take 3 rounds of SECONDS_PER_TARGET, not 5.
jobs_max="${FUZZ_JOBS:-$(nproc)}"
if ! [[ "$jobs_max" =~ ^[0-9]+$ ]] || [ "$jobs_max" -lt 1 ]; then
  echo "fuzz.sh: FUZZ_JOBS must be a whole number >= 1, not '$jobs_max'" >&2
  exit 2
fi
running=0
for entry in "${TARGETS[@]}"; do
  if [ "$running" -ge "$jobs_max" ]; then wait -n || true; running=$((running - 1)); fi
  fuzz_one "$entry" &
  running=$((running + 1))
done
wait || true

failed=0
summary=()
for entry in "${TARGETS[@]}"; do
  read -r target _ <<<"$entry"
  rc=$(cat "$LOGS/$target.rc" 2>/dev/null || echo 1)
  summary+=("$(cat "$LOGS/$target.summary" 2>/dev/null || echo "$target: no result")")
  if [ "$rc" -ne 0 ]; then
    failed=1
    echo "fuzz: $target FAILED; the end of $LOGS/$target.log:" >&2
    tail -n 40 "$LOGS/$target.log" >&2
  fi
  rm -f "$LOGS/$target.rc" "$LOGS/$target.summary"
done
rm -rf "$TMPDIR"

echo "fuzz: ${SECONDS_PER_TARGET} s a target"
printf '  %s\n' "${summary[@]}"
if [ "$failed" -ne 0 ]; then
  echo "fuzz: FAILED; reproduce with build/asan/fuzz/<target> <artifact> (docs/testing.md)" >&2
  exit 1
fi
