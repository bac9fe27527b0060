#!/usr/bin/env bash
# Interrupted work loses nothing and is never half-written.
#   interrupt.sh GEOLOC_BINARY SOURCE_DIR WORK_DIR MODE RUNS
# 1. A Monte Carlo (MODE rendered or synthetic, RUNS runs) is stopped by
#    SIGINT and by SIGKILL at random points, then resumed with --resume until
#    it finishes: its JSON and CSV are byte-identical to an uninterrupted
#    run's, and every run is computed exactly once over all the attempts
#    (SIGINT: the runs in flight finish and are journaled; SIGKILL: the
#    journal's whole records are reused, a run cut short is run again).
# 2. `geoloc run` killed with SIGKILL at several points leaves --out holding
#    either the old complete set of outputs or the new one, never a mixture.
# The kill points come from $RANDOM seeded by INTERRUPT_SEED (printed).
set -u
geoloc="$1"; src="$2"; work="$3"; mode="$4"; runs="$5"
rm -rf "$work"; mkdir -p "$work"
seed="${INTERRUPT_SEED:-$(date +%s)}"; RANDOM=$seed
echo "interrupt.sh: kill points from INTERRUPT_SEED=$seed"
failures=0; checks=0
check() {  # check NAME CONDITION-EXIT-CODE MESSAGE
  checks=$((checks + 1))
  if [ "$2" -eq 0 ]; then echo "ok   $1"; else echo "FAIL $1: $3"; failures=$((failures + 1)); fi
}

if [ "$mode" = rendered ]; then
  scenario="$src/scenes/tags/overflight_tags.yaml"
  light=(--set render.spp=1 --set camera.frame_rate_hz=2)
else
  scenario="$src/scenes/paper/loiter.yaml"
  light=()
fi
mc() { exec "$geoloc" montecarlo "$scenario" --mode "$mode" --runs "$runs" --threads 2 ${light[@]+"${light[@]}"} "$@"; }

# The uninterrupted study, and how long it takes.
t0=$(date +%s%N)
(mc --json "$work/whole.json" --csv "$work/whole.csv" >/dev/null 2>"$work/whole.log")
check "uninterrupted study" $? "exit non-zero: $(tail -2 "$work/whole.log")"
whole_ms=$(( ($(date +%s%N) - t0) / 1000000 ))
echo "uninterrupted: ${whole_ms} ms"

# interrupted_study NAME SIGNALS...: one attempt per signal, each stopped at
# a random point, then a last attempt to the end.
interrupted_study() {
  local name="$1"; shift
  local out="$work/$name" computed=0 attempt=0
  for sig in "$@" none; do
    attempt=$((attempt + 1))
    local before=0
    [ -f "$out.json.journal" ] && before=$(($(wc -l <"$out.json.journal") - 1))
    local resume=(); [ -f "$out.json.journal" ] && resume=(--resume)
    (mc --json "$out.json" --csv "$out.csv" "${resume[@]}" >"$out.$attempt.out" 2>"$out.$attempt.log") &
    local pid=$!
    if [ "$sig" != none ]; then
      # From the moment the command has its handler (it names its journal),
      # so the signal meets the study, not the dynamic loader.
      local waited=0
      until grep -q "geoloc montecarlo: journal" "$out.$attempt.log" 2>/dev/null || [ $waited -ge 600 ]; do
        sleep 0.1; waited=$((waited + 1))
      done
      local delay_ms=$(( RANDOM % (whole_ms * 3 / 4 + 1) ))
      sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
      kill -"$sig" "$pid" 2>/dev/null
    fi
    wait "$pid" 2>/dev/null; local rc=$?
    local done_here
    if [ "$sig" = KILL ] && [ "$rc" -ne 0 ]; then
      # The killed process printed nothing: its finished runs are the whole
      # records it added to the journal. (A study that finished before the
      # signal came exits 0, removes its journal and reports its counts as
      # any other finished attempt does, below.)
      local after=0
      [ -f "$out.json.journal" ] && after=$(($(wc -l <"$out.json.journal") - 1))
      done_here=$((after - before))
      echo "  $name attempt $attempt: SIGKILL, exit $rc, journaled $done_here run(s)"
    else
      done_here=$(sed -n 's/.*computed \([0-9]*\) run(s), reused \([0-9]*\).*/\1/p' "$out.$attempt.log")
      local reused; reused=$(sed -n 's/.*reused \([0-9]*\) from.*/\1/p' "$out.$attempt.log")
      echo "  $name attempt $attempt: ${sig}, exit $rc, computed ${done_here:-?}, reused ${reused:-?}"
      if [ "$sig" = KILL ] && [ "$rc" -eq 0 ]; then
        echo "  (finished before the SIGKILL came)"
      fi
      if [ "$sig" = INT ] && [ "$rc" -ne 130 ] && [ "$rc" -ne 0 ]; then
        check "$name SIGINT exit code" 1 "exit $rc, expected 130 (or 0 if it had finished)"
      fi
      if [ "$rc" -eq 130 ] && ! grep -q "resume with:.*--resume" "$out.$attempt.log"; then
        check "$name says how to resume" 1 "$(tail -2 "$out.$attempt.log")"
      fi
      if [ -n "${reused:-}" ] && [ "$reused" -ne "$before" ]; then
        check "$name reuses every journaled run" 1 "reused $reused of $before"
      fi
    fi
    computed=$((computed + ${done_here:-0}))
    [ "$rc" -eq 0 ] && break
  done
  cmp -s "$out.json" "$work/whole.json"
  check "$name: JSON byte-identical to the uninterrupted run" $? "$(diff "$out.json" "$work/whole.json" | head -5)"
  cmp -s "$out.csv" "$work/whole.csv"
  check "$name: CSV byte-identical to the uninterrupted run" $? "differs"
  [ "$computed" -eq "$runs" ]
  check "$name: every run computed exactly once ($computed of $runs)" $? "computed $computed"
  [ ! -e "$out.json.journal" ]
  check "$name: journal removed once the outputs are written" $? "still there"
}
interrupted_study sigint INT INT
interrupted_study sigkill KILL KILL
interrupted_study mixed KILL INT

# 2. geoloc run: the old complete set or the new one, whatever the kill point.
if [ "$mode" = rendered ]; then
  tags="$src/scenes/tags/overflight_tags.yaml"
  run_args=(--set render.spp=1 --set camera.frame_rate_hz=2 --save-frames)
else  # the sanitizer build: a synthetic flight, the same publishing code
  tags="$src/scenes/paper/overflight.yaml"
  run_args=()
fi
"$geoloc" run "$tags" --out "$work/old" --seed 1 ${run_args[@]+"${run_args[@]}"} >/dev/null 2>&1
t0=$(date +%s%N)
"$geoloc" run "$tags" --out "$work/new" --seed 2 ${run_args[@]+"${run_args[@]}"} >/dev/null 2>&1
run_ms=$(( ($(date +%s%N) - t0) / 1000000 ))
digest() { (cd "$1" && find . -type f | sort | xargs md5sum); }
old=$(digest "$work/old"); new=$(digest "$work/new")
[ "$old" != "$new" ]; check "the two seeds give different outputs" $? "same outputs"
for k in 1 2 3 4 5 6; do
  rm -rf "$work/target"; cp -r "$work/old" "$work/target"
  "$geoloc" run "$tags" --out "$work/target" --seed 2 ${run_args[@]+"${run_args[@]}"} >/dev/null 2>&1 &
  pid=$!
  # Spread over the whole run, the last ones near its end (the publish).
  delay_ms=$(( k < 4 ? RANDOM % (run_ms + 1) : run_ms - 400 + RANDOM % 800 ))
  [ "$delay_ms" -lt 0 ] && delay_ms=0
  sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
  kill -KILL "$pid" 2>/dev/null; wait "$pid" 2>/dev/null
  now=$(digest "$work/target")
  if [ "$now" = "$old" ]; then state=old; elif [ "$now" = "$new" ]; then state=new; else state=mixed; fi
  [ "$state" != mixed ]
  check "run killed at ${delay_ms} ms of ${run_ms}: --out holds the $state set" $? "a mixture"
  # A later run cleans the dead run's staging directory and publishes.
  "$geoloc" run "$tags" --out "$work/target" --seed 2 ${run_args[@]+"${run_args[@]}"} >/dev/null 2>&1
  [ "$(digest "$work/target")" = "$new" ] && ! ls -a "$work" | grep -q '\.staging-'
  check "the next run publishes the new set and leaves no staging directory" $? "$(ls -a "$work")"
done

echo "$((checks - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
