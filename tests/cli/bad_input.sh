#!/usr/bin/env bash
# Bad and hostile input to the geoloc command. Each case must end at once
# (its bound is hit; the timeout below is only a guard) with the documented
# exit code, a message naming the file, field or option, and no output.
#   bad_input.sh GEOLOC_BINARY SOURCE_DIR WORK_DIR
set -u
geoloc="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
failures=0; cases=0
# Exit codes (app/exit_codes.h, README).
BAD_INPUT=2; ESTIMATION=3

# expect NAME EXIT_CODE MESSAGE_FRAGMENT "PATHS THAT MUST NOT EXIST" -- geoloc args...
expect() {
  local name="$1" want="$2" fragment="$3" absent="$4"; shift 5
  cases=$((cases + 1))
  local log="$work/$name.log" ok=1
  local t0; t0=$(date +%s%N)
  timeout 60 "$geoloc" "$@" >"$log" 2>&1
  local rc=$?
  local ms=$(( ($(date +%s%N) - t0) / 1000000 ))
  if [ "$rc" -eq 124 ]; then echo "FAIL $name: hung (killed by the 60 s guard)"; ok=0;
  elif [ "$rc" -ne "$want" ]; then echo "FAIL $name: exit $rc, expected $want"; ok=0; fi
  if ! grep -qF -- "$fragment" "$log"; then
    echo "FAIL $name: message lacks '$fragment':"; sed 's/^/    /' "$log" | head -5; ok=0
  fi
  if grep -qE "internal error|terminate called|Sanitizer|Segmentation" "$log"; then
    echo "FAIL $name: crashed or reported an internal error:"; sed 's/^/    /' "$log" | head -5
    ok=0
  fi
  for p in $absent; do
    if [ -e "$p" ]; then echo "FAIL $name: $p was written"; ok=0; fi
  done
  # No temporaries left beside the outputs either.
  if find "$work" -name '*.tmp.*' -o -name '.*.staging-*' | grep -q .; then
    echo "FAIL $name: temporaries left:"; find "$work" -name '*.tmp.*' -o -name '.*.staging-*'
    ok=0
  fi
  if [ "$ok" -eq 1 ]; then echo "ok   $name (exit $rc, ${ms} ms)"; else failures=$((failures + 1)); fi
}

paper="$src/scenes/paper/overflight.yaml"
tags="$src/scenes/tags/overflight_tags.yaml"
h="$work/hostile"
python3 "$src/tests/cli/make_hostile_inputs.py" "$h"
# A copy of the tag scenario with absolute asset paths, to edit.
sed -e 's#\.\./\.\./assets/#'"$src"'/assets/#g' "$tags" >"$work/tags.yaml"
with_model() {  # a tag scenario whose crate model is $1
  sed -e 's#gltf: [^,]*crate.gltf#gltf: '"$1"'#' "$work/tags.yaml" >"$2"
}
with_texture() {  # a tag scenario whose ground texture is $1
  sed -e 's#texture: [^ ]*ground_clutter.png#texture: '"$1"'#' "$work/tags.yaml" >"$2"
}

# --- the scenario file itself ---------------------------------------------
expect scenario_dev_zero $BAD_INPUT "/dev/zero: cannot read the scenario file: it is a character device" \
  "$work/o" -- run /dev/zero --out "$work/o"
expect scenario_directory $BAD_INPUT "it is a directory" "" -- montecarlo "$src/scenes"
mkfifo "$work/fifo.yaml"
expect scenario_fifo $BAD_INPUT "it is a FIFO; give a regular file" "" -- montecarlo "$work/fifo.yaml"
expect scenario_missing $BAD_INPUT "no_such.yaml: cannot read the scenario file (No such file" "" -- \
  montecarlo "$work/no_such.yaml"
truncate -s 5M "$work/huge.yaml"
expect scenario_over_cap $BAD_INPUT "over the limit of 4 MiB" "" -- montecarlo "$work/huge.yaml"
printf 'maneuver: [overflight\n' >"$work/syntax.yaml"
expect yaml_syntax $BAD_INPUT "syntax.yaml:" "" -- montecarlo "$work/syntax.yaml"
: >"$work/empty.yaml"
expect empty_scenario $BAD_INPUT "empty.yaml" "" -- montecarlo "$work/empty.yaml"
head -c 3000 "$src/assets/crate.png" >"$work/binary.yaml"
expect binary_scenario $BAD_INPUT "binary.yaml" "" -- montecarlo "$work/binary.yaml"
printf 'maneuver: overflight\ncamera:\n  mount: forward\n  width_px: 640\n  height_px: 480\n  fov_deg: 30\n  sigma_px: 3\n' >"$work/bad_key.yaml"
expect unknown_key_in_file $BAD_INPUT "bad_key.yaml:7: unknown key 'sigma_px'" "" -- \
  montecarlo "$work/bad_key.yaml"
printf 'name: "caf\xe9"\n' | cat - "$paper" | grep -v '^name:' >/dev/null
{ printf 'name: caf\xe9\n'; grep -v '^name:' "$paper"; } >"$work/latin1.yaml"
expect name_not_utf8 $BAD_INPUT "latin1.yaml:1: name: is not valid UTF-8 text" "$work/o" -- \
  run "$work/latin1.yaml" --out "$work/o"

# --- fields out of range: each names the field, its limit and unit ---------
expect unknown_key_override $BAD_INPUT "did you mean 'sigma_px'" "$work/o" -- \
  run "$paper" --out "$work/o" --set sensors.sigma_pxx=1
expect malformed_override $BAD_INPUT "--set sensors: malformed override" "" -- \
  montecarlo "$paper" --set sensors
expect override_into_scalar $BAD_INPUT "'maneuver' holds 'overflight', not a map" "" -- \
  montecarlo "$paper" --set maneuver.x=1
expect frame_rate_huge $BAD_INPUT "camera.frame_rate_hz must be in (0, 1000] Hz (got 1e+12)" "$work/mc.json" -- \
  montecarlo "$paper" --threads 2 --set camera.frame_rate_hz=1e12 --json "$work/mc.json"
expect gps_rate_huge $BAD_INPUT "sensors.gps_rate_hz must be in (0, 1000] Hz" "" -- \
  montecarlo "$paper" --set sensors.gps_rate_hz=1e12
expect length_huge $BAD_INPUT "flight.line.length_m must be in (0, 100000] m" "" -- \
  montecarlo "$paper" --set flight.line.length_m=1e300
expect duration_huge $BAD_INPUT "over the limit of 36000 s" "" -- \
  montecarlo "$paper" --set flight.speed_mps=1e-6
expect frames_huge $BAD_INPUT "camera frames, over the limit of 100000" "" -- \
  montecarlo "$paper" --set flight.line.length_m=100000 --set flight.speed_mps=300 \
  --set camera.frame_rate_hz=1000
expect image_huge $BAD_INPUT "camera.width_px x height_px: 100000 x" "" -- \
  montecarlo "$paper" --set camera.width_px=100000
expect image_int_overflow $BAD_INPUT "camera.width_px: expected an integer" "" -- \
  montecarlo "$paper" --set camera.width_px=1e30
expect negative_speed $BAD_INPUT "flight.speed_mps must be in (0, 300] m/s (got -1)" "" -- \
  montecarlo "$paper" --set flight.speed_mps=-1
expect nan_speed $BAD_INPUT "flight.speed_mps must be in (0, 300] m/s (got nan)" "" -- \
  montecarlo "$paper" --set flight.speed_mps=.nan
expect distortion_absurd $BAD_INPUT "camera.distortion: the lens model cannot be inverted over the image" "" -- \
  montecarlo "$paper" --set camera.distortion.k1=1e300
expect fov_zero $BAD_INPUT "camera.fov_deg must be in (0, 180)" "" -- \
  montecarlo "$paper" --set camera.fov_deg=0
expect depression_90 $BAD_INPUT "camera.depression_deg must be in [0, 90)" "" -- \
  montecarlo "$paper" --set camera.depression_deg=90
expect negative_sigma $BAD_INPUT "sensors.sigma_px must be >= 0" "" -- \
  montecarlo "$paper" --set sensors.sigma_px=-1
expect shot_outside_flight $BAD_INPUT "target.shot_time_s must be within the flight" "" -- \
  montecarlo "$paper" --set target.shot_time_s=1e9
expect spp_not_square $BAD_INPUT "render.spp must be a square number" "" -- \
  montecarlo "$work/tags.yaml" --set render.spp=3
expect detector_out_of_range $BAD_INPUT "detector.quad_decimate must be in [1, 16]" "$work/o" -- \
  run "$tags" --out "$work/o" --set detector.quad_decimate=0.5
expect detector_threads $BAD_INPUT "detector.threads must be 1" "" -- \
  montecarlo "$tags" --set detector.threads=2
sed -e 's/id: 0, size_m: 1.5/id: 99999, size_m: 1.5/' "$work/tags.yaml" >"$work/bad_id.yaml"
expect tag_id_outside_family $BAD_INPUT "99999" "$work/o" -- run "$work/bad_id.yaml" --out "$work/o"
tags_list="["; for i in $(seq 1001); do tags_list="$tags_list{id: 0, size_m: 1},"; done
expect too_many_tags $BAD_INPUT "world.tags: 1001 items, over the limit of 1000" "" -- \
  montecarlo "$work/tags.yaml" --set "world.tags=${tags_list%,}]"

# --- assets: textures and glTF ----------------------------------------------
with_texture /dev/zero "$work/tex_zero.yaml"
expect texture_dev_zero $BAD_INPUT "/dev/zero: cannot read the texture: it is a character device" "$work/o" -- \
  run "$work/tex_zero.yaml" --out "$work/o"
with_texture "$h/huge_dimensions.png" "$work/tex_huge.yaml"
expect texture_huge_dimensions $BAD_INPUT "30000" "$work/o" -- run "$work/tex_huge.yaml" --out "$work/o"
with_texture "$work/no_such.png" "$work/tex_missing.yaml"
expect texture_missing $BAD_INPUT "world.ground.texture" "$work/o" -- \
  run "$work/tex_missing.yaml" --out "$work/o"
for g in accessor_wrap:accessors texcoord_index:99 node_fan:node node_cycle:node \
         draco:KHR_draco_mesh_compression huge_texture:30000 dev_zero_buffer:/dev/zero; do
  file="${g%%:*}"; fragment="${g#*:}"
  with_model "$h/$file.gltf" "$work/model_$file.yaml"
  expect "gltf_$file" $BAD_INPUT "$fragment" "$work/o" -- run "$work/model_$file.yaml" --out "$work/o"
done
with_model /dev/zero "$work/model_zero.yaml"
expect gltf_dev_zero $BAD_INPUT "/dev/zero" "$work/o" -- run "$work/model_zero.yaml" --out "$work/o"

# --- options -----------------------------------------------------------------
expect seed_negative $BAD_INPUT "--seed" "" -- montecarlo "$paper" --seed -1
expect runs_zero $BAD_INPUT "--runs: Value 0 not in range 1 to 1000000" "" -- montecarlo "$paper" --runs 0
expect runs_huge $BAD_INPUT "--runs" "" -- montecarlo "$paper" --runs 1000000000000
expect runs_text $BAD_INPUT "--runs" "" -- montecarlo "$paper" --runs many
expect threads_negative $BAD_INPUT "--threads" "" -- montecarlo "$paper" --threads -1
expect mode_unknown $BAD_INPUT "--mode" "" -- montecarlo "$paper" --mode photoreal
expect rendered_without_world $BAD_INPUT "world" "$work/o" -- run "$paper" --mode rendered --out "$work/o"
expect montecarlo_rendered_without_world $BAD_INPUT "needs a \`world:\` block" "" -- \
  montecarlo "$paper" --mode rendered --runs 2
expect save_frames_synthetic $BAD_INPUT "--save-frames needs the rendered mode" "$work/o" -- \
  run "$paper" --mode synthetic --save-frames --out "$work/o"
expect render_frames_bad $BAD_INPUT "--frames 5:2" "" -- render "$tags" --frames 5:2 --out "$work/r"
expect render_without_world $BAD_INPUT "no world: block" "" -- render "$paper" --out "$work/r"
expect check_zero_threads $BAD_INPUT "--threads: threads must be >= 1" "" -- check --threads 0
expect check_missing_ground $BAD_INPUT "--ground" "" -- check --ground "$work/no_such_texture.png"
expect no_subcommand $BAD_INPUT "A subcommand is required" "" --
expect unknown_subcommand $BAD_INPUT "subcommand" "" -- fly "$paper"

# --- outputs: claimed before any work, never over an input -------------------
cp "$paper" "$work/keep.yaml"; sum_before=$(md5sum <"$work/keep.yaml")
expect json_is_the_scenario $BAD_INPUT "--json $work/keep.yaml: that is an input" "" -- \
  montecarlo "$work/keep.yaml" --json "$work/keep.yaml"
[ "$(md5sum <"$work/keep.yaml")" = "$sum_before" ] || { echo "FAIL json_is_the_scenario: scenario changed"; failures=$((failures + 1)); }
expect json_dir_missing $BAD_INPUT "--json $work/nodir/mc.json: the directory $work/nodir does not exist" "" -- \
  montecarlo "$paper" --runs 100000 --json "$work/nodir/mc.json"
mkdir -p "$work/adir"
expect csv_is_a_directory $BAD_INPUT "--csv $work/adir: that is a directory" "" -- \
  montecarlo "$paper" --csv "$work/adir"
expect json_equals_csv $BAD_INPUT "--json and --csv name the same file" "$work/same" -- \
  montecarlo "$paper" --json "$work/same" --csv "$work/same"
expect check_json_dir_missing $BAD_INPUT "--json $work/nodir/c.json: the directory" "" -- \
  check --json "$work/nodir/c.json"
echo "not a directory" >"$work/afile"
expect out_is_a_file $BAD_INPUT "--out $work/afile: exists and is not a directory" "" -- \
  run "$paper" --out "$work/afile"
mkdir -p "$work/thesis"; echo precious >"$work/thesis/chapter1.tex"
expect out_is_foreign $BAD_INPUT "is not a geoloc output directory (it has no report.md)" "$work/thesis/report.md" -- \
  run "$paper" --out "$work/thesis"
[ -f "$work/thesis/chapter1.tex" ] || { echo "FAIL out_is_foreign: the user's file went"; failures=$((failures + 1)); }
mkdir -p "$work/holds"; cp "$paper" "$work/holds/s.yaml"; : >"$work/holds/report.md"
expect out_holds_the_scenario $BAD_INPUT "it holds an input" "$work/holds/estimate.json" -- \
  run "$work/holds/s.yaml" --out "$work/holds"
expect junit_inside_out $BAD_INPUT "is inside --out $work/jo, which the run replaces as a whole" "$work/jo" -- \
  run "$paper" --out "$work/jo" --junit "$work/jo/../jo/junit.xml"
expect out_parent_missing $BAD_INPUT "the directory $work/nodir does not exist" "$work/nodir" -- \
  run "$paper" --out "$work/nodir/run"
expect resume_without_journal $BAD_INPUT "--resume needs a journal" "" -- \
  montecarlo "$paper" --resume
echo 'not a journal' >"$work/j.json.journal"
expect journal_without_resume $BAD_INPUT "pass --resume to continue that study" "$work/j.json" -- \
  montecarlo "$paper" --json "$work/j.json"
expect journal_foreign $BAD_INPUT "not a geoloc study journal" "$work/j.json" -- \
  montecarlo "$paper" --json "$work/j.json" --resume
rm -f "$work/j.json.journal"

# --- estimation failures: exit 3, a report marked FAILED, no estimate.json ---
for c in "goi_never_in_view:goi.east_m=400" "target_never_seen:target.east_m=500"; do
  name="${c%%:*}"; set_arg="${c#*:}"
  expect "$name" $ESTIMATION "no method calibrated and located the target" "$work/$name/estimate.json" -- \
    run "$paper" --out "$work/$name" --set "$set_arg"
  if ! grep -q "FAILED" "$work/$name/report.md" 2>/dev/null || [ ! -f "$work/$name/detections.csv" ]; then
    echo "FAIL $name: no report.md marked FAILED with detections.csv beside it"; failures=$((failures + 1))
  fi
done
expect montecarlo_all_failed $ESTIMATION "every run failed" "" -- \
  montecarlo "$paper" --runs 3 --set target.east_m=500

echo "$((cases - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
