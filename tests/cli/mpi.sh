#!/usr/bin/env bash
# Studies over MPI ranks (issue 15, docs/distributed.md): the same bytes at
# any scale.
#   mpi.sh GEOLOC SOURCE_DIR WORK_DIR MPIRUN [distributed|refused] [rendered|synthetic]
# 1. `mpirun -n 2 geoloc ...` against `geoloc ...` (one process): a synthetic
#    Monte Carlo (ranks 1 and 2 x threads 1 and 2), a short rendered one, a
#    3-point sweep and a budget; their outputs compared with cmp (sweep.json
#    without its `execution` block, which records the machine and timing).
# 2. SIGKILL of rank 1 mid-study (a rendered Monte Carlo, once runs are
#    journaled), then `mpirun -n 2 ... --resume`; SIGKILL of rank 0, then a
#    single process with --resume; SIGTERM (a scheduler's time limit), then
#    --resume: each gives the uninterrupted bytes.
# 3. A rank that throws (here: given a scenario that is not there, through
#    mpirun's MPMD syntax) stops the study with exit 9 naming the rank.
# With `refused` (a build without MPI): under mpirun the command exits 7
# saying how to get the MPI build, and writes nothing. With `synthetic` (the
# sanitizer build, where rendering is slow) a synthetic loiter of 60 runs
# (0.2 s a run there: 6 s on 2 ranks, long enough for the kills and the
# SIGTERM of 2 to land before its last run) stands in for the rendered study
# in 1b, 2 and 3.
# As root, OpenMPI needs its run-as-root switches (set below).
set -u
geoloc="$1"; src="$2"; work="$3"; mpirun="$4"; what="${5:-distributed}"; kind="${6:-rendered}"
rm -rf "$work"; mkdir -p "$work"
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
# Two ranks on a machine of any size; no network interface is needed.
export OMPI_MCA_rmaps_base_oversubscribe=1
failures=0; checks=0
check() {  # check NAME CONDITION-EXIT-CODE MESSAGE
  checks=$((checks + 1))
  if [ "$2" -eq 0 ]; then echo "ok   $1"; else echo "FAIL $1: $3"; failures=$((failures + 1)); fi
}
finish() {
  echo "mpi.sh: $((checks - failures)) of $checks checks passed"
  [ "$failures" -eq 0 ]
  exit $?
}

paper="$src/scenes/paper/overflight.yaml"
tags="$src/scenes/tags/overflight_tags.yaml"
light=(--set render.spp=1 --set camera.frame_rate_hz=2)
# The study of 1b, 2 and 3: short rendered runs, or many synthetic ones.
if [ "$kind" = rendered ]; then
  runs=8; study=("$tags" --mode rendered --runs $runs --threads 1 "${light[@]}")
else
  runs=60; study=("$src/scenes/paper/loiter.yaml" --runs $runs --threads 1)
fi

if [ "$what" = refused ]; then
  "$mpirun" -n 2 "$geoloc" montecarlo "$paper" --runs 5 --json "$work/r.json" \
    >"$work/refused.out" 2>"$work/refused.log"
  rc=$?
  [ "$rc" -ne 0 ]
  check "without MPI, mpirun -n 2 geoloc montecarlo fails" $? "exit $rc"
  grep -q "built without MPI" "$work/refused.log" &&
    grep -q "openmpi-bin libopenmpi-dev" "$work/refused.log"
  check "it says how to get the MPI build" $? "$(head -3 "$work/refused.log")"
  [ ! -e "$work/r.json" ] && [ ! -e "$work/r.json.journal" ]
  check "and writes nothing" $? "$(ls "$work")"
  finish
fi

# same NAME A B: cmp of two files.
same() {
  cmp -s "$2" "$3"
  check "$1" $? "$(cmp "$2" "$3" 2>&1 | head -1)"
}

# 1. Synthetic: one process, then 2 ranks of 1 and of 2 threads.
mc_synthetic() { "$geoloc" montecarlo "$paper" --runs 40 --set 'estimator.methods=[usual,paper,joint]' "$@"; }
mc_synthetic --threads 1 --json "$work/s1.json" --csv "$work/s1.csv" >/dev/null 2>"$work/s1.log"
check "synthetic, one process" $? "$(tail -2 "$work/s1.log")"
for threads in 1 2; do
  "$mpirun" -n 2 "$geoloc" montecarlo "$paper" --runs 40 --set 'estimator.methods=[usual,paper,joint]' \
    --threads $threads --json "$work/s2t$threads.json" --csv "$work/s2t$threads.csv" \
    >/dev/null 2>"$work/s2t$threads.log"
  check "synthetic, mpirun -n 2, $threads thread(s) per rank" $? "$(tail -3 "$work/s2t$threads.log")"
  same "synthetic, 2 ranks x $threads thread(s): JSON byte-identical" "$work/s1.json" "$work/s2t$threads.json"
  same "synthetic, 2 ranks x $threads thread(s): CSV byte-identical" "$work/s1.csv" "$work/s2t$threads.csv"
done
grep -q "rank 1 of 2 (pid" "$work/s2t1.log" && grep -q "rank 1 computed" "$work/s2t1.log"
check "rank 1 took part" $? "$(grep rank "$work/s2t1.log")"
[ ! -e "$work/s2t1.json.journal" ]
check "rank 0 removed the journal once the outputs were written" $? "still there"

# 1b. The rendered study (8 short runs): one process, then 2 ranks of 1 thread.
"$geoloc" montecarlo "${study[@]}" --json "$work/r1.json" --csv "$work/r1.csv" >/dev/null 2>"$work/r1.log"
check "$kind, one process" $? "$(tail -2 "$work/r1.log")"
"$mpirun" -n 2 "$geoloc" montecarlo "${study[@]}" --json "$work/r2.json" --csv "$work/r2.csv" \
  >/dev/null 2>"$work/r2.log"
check "$kind, mpirun -n 2" $? "$(tail -3 "$work/r2.log")"
same "$kind, 2 ranks: JSON byte-identical" "$work/r1.json" "$work/r2.json"
same "$kind, 2 ranks: CSV byte-identical" "$work/r1.csv" "$work/r2.csv"
n=$(sed -n 's/.*rank 1 computed \([0-9]*\) run(s).*/\1/p' "$work/r2.log")
[ "${n:-0}" -ge 1 ] && [ "${n:-0}" -lt $runs ]
check "$kind: the runs were shared (rank 1 computed ${n:-none} of $runs)" $? "$(grep rank "$work/r2.log")"

# 1c. A 3-point sweep: one process, then 2 ranks of 2 threads.
sweep() {
  "$geoloc" sweep "$paper" --vary sensors.sigma_px=0.5,1,2 --runs 20 \
    --set 'estimator.methods=[usual,paper,joint]' "$@"
}
sweep --threads 1 --out "$work/w1" >/dev/null 2>"$work/w1.log"
check "sweep, one process" $? "$(tail -2 "$work/w1.log")"
"$mpirun" -n 2 "$geoloc" sweep "$paper" --vary sensors.sigma_px=0.5,1,2 --runs 20 \
  --set 'estimator.methods=[usual,paper,joint]' --threads 2 --out "$work/w2" >/dev/null 2>"$work/w2.log"
check "sweep, mpirun -n 2" $? "$(tail -3 "$work/w2.log")"
same "sweep, 2 ranks: sweep.csv byte-identical" "$work/w1/sweep.csv" "$work/w2/sweep.csv"
same "sweep, 2 ranks: report.html byte-identical" "$work/w1/report.html" "$work/w2/report.html"
python3 - "$work/w1/sweep.json" "$work/w2/sweep.json" <<'PY'
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:])
for j in (a, b):
    del j["execution"]  # machine, thread count, timing: documented as such
sys.exit(0 if a == b else 1)
PY
check "sweep, 2 ranks: sweep.json the same but for execution" $? "they differ"
"$geoloc" budget "$paper" --runs 10 --threads 1 --out "$work/b1" >/dev/null 2>"$work/b1.log"
check "budget, one process" $? "$(tail -2 "$work/b1.log")"
"$mpirun" -n 2 "$geoloc" budget "$paper" --runs 10 --threads 1 --out "$work/b2" >/dev/null 2>"$work/b2.log"
check "budget, mpirun -n 2" $? "$(tail -3 "$work/b2.log")"
for f in budget.csv budget.txt report.html; do
  same "budget, 2 ranks: $f byte-identical" "$work/b1/$f" "$work/b2/$f"
done

# 2. SIGKILL of one rank mid-study, then --resume.
# killed NAME RANK: starts the study under mpirun, kills RANK once
# two runs are journaled; the journal must hold them and mpirun must fail.
killed() {
  local name="$1" rank="$2" out="$work/$1"
  ("$mpirun" -n 2 "$geoloc" montecarlo "${study[@]}" --json "$out.json" --csv "$out.csv" \
    >"$out.out" 2>"$out.log") &
  local job=$! waited=0
  until [ -f "$out.json.journal" ] && [ "$(wc -l <"$out.json.journal")" -ge 3 ] || [ $waited -ge 1200 ]; do
    sleep 0.05; waited=$((waited + 1))
  done
  local pid
  pid=$(sed -n "s/.*rank $rank of 2 (pid \([0-9]*\),.*/\1/p" "$out.log")
  [ -n "$pid" ] && kill -KILL "$pid"
  wait "$job"; local rc=$?
  local held=$(($(wc -l <"$out.json.journal") - 1))
  echo "  $name: killed rank $rank (pid ${pid:-?}) with $held run(s) journaled; mpirun exit $rc"
  [ -n "$pid" ] && [ "$rc" -ne 0 ] && [ ! -e "$out.json" ]
  check "$name: SIGKILL of rank $rank ends the study, no output written" $? "pid ${pid:-none}, exit $rc"
  [ "$held" -ge 2 ] && [ "$held" -lt $runs ]
  check "$name: the journal holds the finished runs ($held)" $? "$held records"
}
resumed() {  # resumed NAME LAUNCH...: the study resumed by LAUNCH, compared with the whole one
  local name="$1" out="$work/$1"; shift
  "$@" "$geoloc" montecarlo "${study[@]}" --json "$out.json" --csv "$out.csv" --resume \
    >"$out.2.out" 2>"$out.2.log"
  check "$name: --resume finishes" $? "$(tail -3 "$out.2.log")"
  local line; line=$(grep "computed .* run(s), reused" "$out.2.log")
  local c r
  c=$(sed -n 's/.*computed \([0-9]*\) run(s).*/\1/p' <<<"$line")
  r=$(sed -n 's/.*reused \([0-9]*\) from.*/\1/p' <<<"$line")
  [ "${r:-0}" -ge 2 ] && [ $(( ${c:-0} + ${r:-0} )) -eq $runs ]
  check "$name: the journaled runs are reused (reused ${r:-?}, computed ${c:-?})" $? "$line"
  same "$name: JSON byte-identical to the uninterrupted study" "$work/$ref.json" "$out.json"
  same "$name: CSV byte-identical to the uninterrupted study" "$work/$ref.csv" "$out.csv"
}
ref=r1  # the uninterrupted study the resumed ones are compared with
killed kill_rank1 1
resumed kill_rank1 "$mpirun" -n 2
killed kill_rank0 0
resumed kill_rank0  # on one process: a new allocation of any size

# 2b. SIGTERM, as a scheduler's time limit sends it (mpirun passes it to
# the ranks): the runs in flight finish and are journaled, rank 0 says how
# to resume, and --resume gives the same bytes. The rendered study runs 4
# times as long here, so that the signal, which mpirun passes on after a
# delay of its own, lands before the last run (its 8 short runs could all
# finish first); the sanitizer build's synthetic study takes long enough.
if [ "$kind" = rendered ]; then
  runs=$((4 * runs))
  for i in "${!study[@]}"; do [ "${study[$i]}" = --runs ] && study[$((i + 1))]=$runs; done
  "$geoloc" montecarlo "${study[@]}" --json "$work/r4.json" --csv "$work/r4.csv" >/dev/null \
    2>"$work/r4.log"
  check "$kind, $runs runs, one process (the SIGTERM case's reference)" $? "$(tail -2 "$work/r4.log")"
  ref=r4
fi
(exec "$mpirun" -n 2 "$geoloc" montecarlo "${study[@]}" --json "$work/term.json" \
  --csv "$work/term.csv" >"$work/term.out" 2>"$work/term.log") &
job=$!; waited=0
until [ -f "$work/term.json.journal" ] && [ "$(wc -l <"$work/term.json.journal")" -ge 3 ] ||
  [ $waited -ge 1200 ]; do
  sleep 0.05; waited=$((waited + 1))
done
kill -TERM "$job" 2>/dev/null  # mpirun (exec'd)
wait "$job"; rc=$?
grep -q "interrupted after .* resume with:" "$work/term.log" && [ ! -e "$work/term.json" ]
check "SIGTERM: rank 0 stops cleanly, says how to resume, writes no output (exit $rc)" $? \
  "$(grep -v '^ ' "$work/term.log" | head -8)"
resumed term "$mpirun" -n 2

# 3. A rank that throws: rank 1 is given a scenario that is not there.
# (A long study: rank 0 is still serving when rank 1's error comes.)
"$mpirun" -n 1 "$geoloc" montecarlo "${study[@]}" --json "$work/t.json" \
  : -n 1 "$geoloc" montecarlo "$work/missing.yaml" "${study[@]:1}" --json "$work/t.json" \
  >"$work/throws.out" 2>"$work/throws.log"
rc=$?
grep -q "rank 1 failed: .*missing.yaml" "$work/throws.log" && grep -q "resume with:" "$work/throws.log"
check "a rank that throws is reported by rank 0 with how to resume" $? "$(grep -v '^ ' "$work/throws.log" | head -6)"
[ "$rc" -ne 0 ] && [ ! -e "$work/t.json" ]
check "and the study fails (exit $rc) with no output" $? "exit $rc"
finish
