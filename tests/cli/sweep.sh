#!/usr/bin/env bash
# geoloc sweep and geoloc budget from the command line.
#   sweep.sh GEOLOC_BINARY SOURCE_DIR WORK_DIR [SCENARIO]
# SCENARIO: the paper scenario swept, loiter (default) or overflight (the
# sanitizer build, where a loiter run is slow).
# 1. A sweep stopped by SIGINT at random points, then by SIGKILL, and resumed
#    with --resume until it finishes: its CSV is byte-identical to an
#    uninterrupted sweep's, no run is computed twice over the SIGINT attempts
#    and a finished point is never run again (each attempt reuses every
#    point the earlier ones finished); the journal is removed at the end and
#    --out appears only then.
# 2. The outputs: the JSON's provenance (version and revision as geoloc
#    --version prints them, the resolved scenario, which loads), the CSV's
#    columns, the budget's files; report.html byte-identical after resuming.
# 3. Bad input: exit 2, a message naming the option, nothing written.
# 4. A rendered sweep's report.html run: progress on stderr; SIGTERM while
#    it renders exits 130 with --out not written, and --resume finishes it.
# The kill points come from $RANDOM seeded by INTERRUPT_SEED (printed).
set -u
geoloc="$1"; src="$2"; work="$3"; swept="${4:-loiter}"
rm -rf "$work"; mkdir -p "$work"
seed="${INTERRUPT_SEED:-$(date +%s)}"; RANDOM=$seed
echo "sweep.sh: kill points from INTERRUPT_SEED=$seed"
failures=0; checks=0
check() {  # check NAME CONDITION-EXIT-CODE MESSAGE
  checks=$((checks + 1))
  if [ "$2" -eq 0 ]; then echo "ok   $1"; else echo "FAIL $1: $3"; failures=$((failures + 1)); fi
}

loiter="$src/scenes/paper/$swept.yaml"
points=4; runs=30
sweep() {
  "$geoloc" sweep "$loiter" --vary sensors.sigma_px=0.5,1,2,4 --runs $runs --threads 2 \
    --set 'estimator.methods=[usual,paper,joint]' "$@"
}

t0=$(date +%s%N)
sweep --out "$work/whole" >"$work/whole.out" 2>"$work/whole.log"
check "uninterrupted sweep" $? "$(tail -2 "$work/whole.log")"
whole_ms=$(( ($(date +%s%N) - t0) / 1000000 ))
echo "uninterrupted: ${whole_ms} ms"
grep -q "points, .* runs, .* runs/s, .* s left" "$work/whole.log"
check "progress on stderr: points, runs, runs per second, time left" $? "$(head -3 "$work/whole.log")"
[ ! -e "$work/whole.journal" ]
check "the journal is removed once the outputs are written" $? "$(ls "$work")"

# interrupted_study NAME SIGNALS...: one attempt per signal, each stopped at
# a random point, then a last attempt to the end.
interrupted_study() {
  local name="$1"; shift
  local out="$work/$name" computed=0 attempt=0 known_done=0
  for sig in "$@" none; do
    attempt=$((attempt + 1))
    local resume=(); [ -d "$out.journal" ] && resume=(--resume)
    local done_before=0
    [ -d "$out.journal" ] && done_before=$(find "$out.journal" -name 'point_*.done' | wc -l)
    (exec "$geoloc" sweep "$loiter" --vary sensors.sigma_px=0.5,1,2,4 --runs $runs --threads 2 \
      --set 'estimator.methods=[usual,paper,joint]' --out "$out" "${resume[@]}" \
      >"$out.$attempt.out" 2>"$out.$attempt.log") &
    local pid=$!
    if [ "$sig" != none ]; then
      local waited=0  # from the moment it has its handler (it names its journal)
      until grep -q "geoloc sweep: journal" "$out.$attempt.log" 2>/dev/null || [ $waited -ge 600 ]; do
        sleep 0.1; waited=$((waited + 1))
      done
      local delay_ms=$(( whole_ms / 10 + RANDOM % (whole_ms / 4 + 1) ))
      sleep "$(printf '%d.%03d' $((delay_ms / 1000)) $((delay_ms % 1000)))"
      kill -"$sig" "$pid" 2>/dev/null
    fi
    wait "$pid" 2>/dev/null; local rc=$?
    local line; line=$(grep "computed .* run(s), reused" "$out.$attempt.log")
    local c r p
    c=$(sed -n 's/.*computed \([0-9]*\) run(s).*/\1/p' <<<"$line")
    r=$(sed -n 's/.*reused \([0-9]*\) run(s).*/\1/p' <<<"$line")
    p=$(sed -n 's/.* and \([0-9]*\) finished point.*/\1/p' <<<"$line")
    echo "  $name attempt $attempt: $sig, exit $rc, computed ${c:--}, reused ${r:--} run(s) and ${p:--} point(s)"
    if [ "$sig" = INT ]; then
      [ "$rc" -eq 130 ] || [ "$rc" -eq 0 ]
      check "$name attempt $attempt: SIGINT exits 130" $? "exit $rc"
      if [ "$rc" -eq 130 ]; then
        grep -q "resume with:.*--resume" "$out.$attempt.log"
        check "$name attempt $attempt says how to resume" $? "$(tail -1 "$out.$attempt.log")"
        [ ! -e "$out" ]
        check "$name attempt $attempt: no --out after an interrupt" $? "$out is there"
      fi
    fi
    if [ "$sig" != KILL ]; then
      # Every point an earlier attempt finished is reused, not run again.
      [ "${p:-x}" = "$done_before" ]
      check "$name attempt $attempt reuses the $done_before finished point(s)" $? "reused ${p:-none}"
      computed=$((computed + ${c:-0}))
      if [ "$rc" -eq 0 ]; then
        # The last attempt: what it reused plus what every attempt computed is the study.
        [ $(( ${r:-0} + ${p:-0} * runs + c )) -eq $((points * runs)) ]
        check "$name: the last attempt completes the study" $? "reused ${r:-0} + ${p:-0} points, computed $c"
      fi
    fi
    [ "$rc" -eq 0 ] && break
  done
  cmp -s "$out/sweep.csv" "$work/whole/sweep.csv"
  check "$name: CSV byte-identical to the uninterrupted sweep" $? \
    "$(diff "$out/sweep.csv" "$work/whole/sweep.csv" | head -4)"
  cmp -s "$out/report.html" "$work/whole/report.html"
  check "$name: report.html byte-identical to the uninterrupted sweep's" $? "they differ"
  [ ! -e "$out.journal" ]
  check "$name: journal removed" $? "still there"
  echo "$computed"  >"$out.computed"
}
interrupted_study sigint INT INT
computed=$(cat "$work/sigint.computed")
[ "$computed" -eq $((points * runs)) ]
check "sigint: no run computed twice ($computed of $((points * runs)) over the attempts)" $? "computed $computed"
interrupted_study sigkill KILL INT

# 2. The outputs.
version=$("$geoloc" --version)
python3 - "$work/whole/sweep.json" "$version" "$work/resolved.yaml" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
version = sys.argv[2]
assert j["command"] == "sweep", j["command"]
assert version == "geoloc %s (%s)" % (j["version"], j["source_revision"]), (version, j["version"])
assert j["seed"] == 1 and j["runs"] == 30
assert j["axes"] == [{"keys": ["sensors.sigma_px"], "values": ["0.5", "1", "2", "4"]}], j["axes"]
assert j["scenario"]["overrides"] == ["estimator.methods=[usual,paper,joint]"]
assert len(j["points"]) == 4
p = j["points"][2]
assert p["values"] == {"sensors.sigma_px": 2}, p["values"]
assert "sigma_px: 2" in p["resolved_scenario"]
assert p["monte_carlo"]["runs"] == 30
for m in ["usual", "paper", "joint"]:
    assert m in p["figures"], m
assert p["figures"]["joint"]["quantities"]["h_m"]["crlb_sigma"] > 0
assert "seconds" in j["execution"] and "runs_per_second" in j["execution"]
open(sys.argv[3], "w").write(p["resolved_scenario"])
open(sys.argv[3] + ".mc.json", "w").write(json.dumps(p["monte_carlo"], sort_keys=True))
PY
check "sweep.json: provenance, axes, points, the resolved scenario" $? "see above"
"$geoloc" montecarlo "$work/resolved.yaml" --runs 30 --json "$work/resolved.json" >/dev/null 2>&1
check "the recorded scenario loads and runs" $? "geoloc montecarlo resolved.yaml failed"
python3 - "$work/resolved.json" "$work/resolved.yaml.mc.json" <<'PY'
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
a.pop("source"); b.pop("source")
assert a == b, [k for k in a if a[k] != b.get(k)]
PY
check "geoloc montecarlo on a point's resolved scenario reproduces the point's figures" $? "they differ"
head -1 "$work/whole/sweep.csv" | grep -qx "point,sensors.sigma_px,mode,method,quantity,unit,succeeded,capped,failed,count,rms,rms_se,mean,std,max,crlb_sigma"
check "sweep.csv header" $? "$(head -1 "$work/whole/sweep.csv")"
[ "$(wc -l <"$work/whole/sweep.csv")" -eq $((1 + 4 * (3 + 6 + 6))) ]
check "sweep.csv: one row per point x method x quantity" $? "$(wc -l <"$work/whole/sweep.csv") lines"

"$geoloc" budget "$src/scenes/paper/overflight.yaml" --runs 4 --set 'estimator.methods=[paper]' \
  --out "$work/budget" >"$work/budget.out" 2>"$work/budget.log"
check "budget runs" $? "$(tail -2 "$work/budget.log")"
for f in budget.csv budget.json budget.txt; do
  [ -s "$work/budget/$f" ]; check "budget wrote $f" $? "missing"
done
grep -qF "$(head -3 "$work/budget/budget.txt")" "$work/budget.out"
check "budget prints its table" $? "$(head -3 "$work/budget.out")"
for s in gps_horizontal baro ahrs_yaw ahrs_pitch ahrs_roll yaw_bias pixel all sum_of_sources; do
  grep -q "^$s,.*,paper,h_m," "$work/budget/budget.csv"
  check "budget.csv has $s" $? "no row"
done

# 3. Bad input: exit 2, the option named, nothing written.
expect_bad() {  # expect_bad NAME FRAGMENT -- args...
  local name="$1" fragment="$2"; shift 3
  rm -rf "$work/bad" "$work/bad.journal"
  timeout 60 "$geoloc" "$@" >"$work/$name.log" 2>&1; local rc=$?
  [ "$rc" -eq 2 ] && grep -qF -- "$fragment" "$work/$name.log" && [ ! -e "$work/bad" ] &&
    ! ls -a "$work" | grep -q 'staging'
  check "bad input: $name" $? "exit $rc: $(head -2 "$work/$name.log")"
}
tags="$src/scenes/tags/loiter_tags.yaml"
expect_bad vary_syntax "--vary sensors.sigma_px: expected KEY=V1,V2" -- \
  sweep "$loiter" --vary sensors.sigma_px --out "$work/bad"
expect_bad vary_range "does not lead from START to STOP" -- \
  sweep "$loiter" --vary sensors.sigma_px=0:1:-1 --out "$work/bad"
expect_bad vary_unknown_key "unknown key 'sigma_pxx' in 'sensors'" -- \
  sweep "$loiter" --vary sensors.sigma_pxx=1,2 --out "$work/bad"
expect_bad vary_bad_value "--vary point 1 of 2 (sensors.sigma_px=-1)" -- \
  sweep "$loiter" --vary sensors.sigma_px=1,-1 --out "$work/bad"
expect_bad vary_index "index 5 is out of range: 'world.tags' has 4 item(s)" -- \
  sweep "$tags" --vary 'world.tags[5].size_m=1,2' --out "$work/bad"
expect_bad set_index "--set world.tags[5].size_m=1: index 5 is out of range" -- \
  sweep "$tags" --vary sensors.sigma_px=1 --set 'world.tags[5].size_m=1' --out "$work/bad"
expect_bad set_not_a_list "'camera' holds a map, not a list" -- \
  montecarlo "$loiter" --runs 1 --set 'camera[0].fov_deg=20'
expect_bad rendered_without_world "needs a \`world:\` block" -- \
  sweep "$loiter" --vary sensors.sigma_px=1 --mode rendered --out "$work/bad"
expect_bad set_and_vary "both set sensors.sigma_px" -- \
  sweep "$loiter" --vary sensors.sigma_px=1 --set sensors.sigma_px=2 --out "$work/bad"
mkdir -p "$work/notours"; echo x >"$work/notours/keep.txt"
expect_bad out_not_ours "--out" -- sweep "$loiter" --vary sensors.sigma_px=1 --out "$work/notours"
[ -f "$work/notours/keep.txt" ]; check "a --out geoloc did not write is left alone" $? "emptied"
mkdir -p "$work/bad.journal"; echo '{}' >"$work/bad.journal/study.json"
"$geoloc" sweep "$loiter" --vary sensors.sigma_px=1 --runs 1 --out "$work/bad" >"$work/stale.log" 2>&1
rc=$?
[ "$rc" -eq 2 ] && grep -q "pass --resume" "$work/stale.log"
check "bad input: a journal there without --resume" $? "exit $rc: $(tail -1 "$work/stale.log")"
"$geoloc" sweep "$loiter" --vary sensors.sigma_px=1 --runs 1 --out "$work/bad" --resume >"$work/other.log" 2>&1
rc=$?
[ "$rc" -eq 2 ] && grep -q "belongs to another study" "$work/other.log" && [ ! -e "$work/bad" ]
check "bad input: --resume into another study's journal" $? "exit $rc: $(tail -1 "$work/other.log")"

# 4. SIGTERM while report.html's run (a rendered point's run 0, through the
#    Monte Carlo's run) renders: exit 130, no --out and no staging left, the
#    journal kept; --resume reuses the point and writes the outputs.
tags_sweep=(sweep "$src/scenes/tags/overflight_tags.yaml" --mode rendered --vary sensors.sigma_px=1
  --runs 1 --threads 2 --set camera.width_px=1600 --set camera.height_px=1200
  --out "$work/report_term")
rm -rf "$work/report_term" "$work/report_term.journal"
"$geoloc" "${tags_sweep[@]}" >"$work/report_term.out" 2>"$work/report_term.log" &
pid=$!  # geoloc itself, which the signal must reach
for _ in $(seq 1 1200); do  # until the report's run shows progress (at most 120 s)
  grep -q "report.html's run: [0-9]*/[0-9]* frames" "$work/report_term.log" && break
  kill -0 "$pid" 2>/dev/null || break
  sleep 0.1
done
kill -TERM "$pid" 2>/dev/null
wait "$pid"; rc=$?
[ "$rc" -eq 130 ] && [ ! -e "$work/report_term" ] && ! ls -a "$work" | grep -q 'staging' &&
  grep -q "interrupted while computing report.html's run.*resume with:.*--resume" \
    "$work/report_term.log" && [ -d "$work/report_term.journal" ]
check "SIGTERM during report.html's run: exit 130, --out not written" $? \
  "exit $rc: $(tail -2 "$work/report_term.log")"
"$geoloc" "${tags_sweep[@]}" --resume >"$work/report_resume.out" 2>"$work/report_resume.log"
rc=$?
[ "$rc" -eq 0 ] && [ -s "$work/report_term/report.html" ] &&
  grep -q "reused 0 run(s) from the journal and 1 finished point(s)" "$work/report_resume.log"
check "the interrupted report resumes" $? "exit $rc: $(tail -2 "$work/report_resume.log")"

# 5. Every bundled study's command (scenes/studies/README.md) loads every
#    point: --plan checks them all and runs nothing.
while IFS= read -r cmd; do
  args=$(sed -e 's/^geoloc //' -e 's/ --out [^ ]*//' <<<"$cmd")
  (cd "$src" && eval "\"\$geoloc\" $args --plan") >"$work/plan.log" 2>&1
  rc=$?
  [ "$rc" -eq 0 ] && grep -q "every point's scenario loads" "$work/plan.log"
  check "bundled study: $args" $? "exit $rc: $(tail -1 "$work/plan.log")"
done < <(grep -o '| `geoloc [^`]*` |$' "$src/scenes/studies/README.md" | sed -e 's/^| `//' -e 's/` |$//')
[ ! -e "$src/out" ] || [ -n "$(ls -A "$src/out" 2>/dev/null)" ]
check "--plan writes nothing" $? "an empty out/ appeared"

echo "$((checks - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
