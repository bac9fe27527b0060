#!/usr/bin/env bash
# `geoloc scenario check` and `geoloc scenario new` (issue 16): the bundled
# scenes and every template are feasible (exit 0) and the templates load;
# the three failures of the issue (a side camera looking away from its
# circle, the GOI never in view, tags too small to detect) exit 8 with a
# message that says what to change, and `geoloc run` fails on them in the
# same words; a ridge hiding the GOI is counted, warned about and, when it
# hides every frame, an error in check and run alike; bad input exits 2;
# `new --out` stages its file.
#   scenario_check.sh GEOLOC_BINARY SOURCE_DIR WORK_DIR
set -u
geoloc="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
failures=0; cases=0
OK=0; BAD_INPUT=2; ESTIMATION=3; INFEASIBLE=8  # app/exit_codes.h
data="$src/tests/cli/data"

# expect NAME EXIT_CODE "FRAGMENT" [more fragments...] -- geoloc args...
expect() {
  local name="$1" want="$2"; shift 2
  local fragments=()
  while [ "$1" != "--" ]; do fragments+=("$1"); shift; done
  shift
  cases=$((cases + 1))
  local log="$work/$name.log" ok=1
  timeout 300 "$geoloc" "$@" >"$log" 2>&1
  local rc=$?
  if [ "$rc" -ne "$want" ]; then echo "FAIL $name: exit $rc, expected $want"; ok=0; fi
  for fragment in "${fragments[@]}"; do
    if ! grep -qF -- "$fragment" "$log"; then
      echo "FAIL $name: output lacks '$fragment'"; ok=0
    fi
  done
  if grep -qE "internal error|terminate called|Sanitizer|Segmentation" "$log"; then
    echo "FAIL $name: crashed or reported an internal error"; ok=0
  fi
  if [ "$ok" -eq 1 ]; then echo "ok   $name (exit $rc)"; else
    sed 's/^/    /' "$log" | tail -20; failures=$((failures + 1)); fi
}

# --- feasible: the bundled scenes ------------------------------------------
for f in "$src"/scenes/paper/*.yaml "$src"/scenes/tags/*.yaml; do
  expect "bundled_$(basename "$f" .yaml)" $OK "feasible" "stereo pairs over the baseline" \
    "maneuver:" -- scenario check "$f"
done

# --- templates: every file under scenes/templates is listed, loads, checks --
for f in "$src"/scenes/templates/*.yaml; do
  t=$(basename "$f" .yaml)
  expect "new_$t" $OK "maneuver:" -- scenario new --template "$t"
  cases=$((cases + 1))
  if cmp -s "$work/new_$t.log" "$f"; then echo "ok   new_${t}_is_the_file"; else
    echo "FAIL new_${t}_is_the_file: stdout differs from $f"; failures=$((failures + 1)); fi
  expect "new_${t}_out" $OK "check it with: geoloc scenario check" -- \
    scenario new --template "$t" --out "$work/$t.yaml"
  expect "check_template_$t" $OK "feasible" "no warnings" -- scenario check "$work/$t.yaml"
done
cases=$((cases + 1))
if find "$work" -name '*.tmp.*' | grep -q .; then
  echo "FAIL new_staging: temporaries left"; failures=$((failures + 1))
else echo "ok   new_staging"; fi

# --- the three failures of issue 16 ----------------------------------------
expect ccw_side_camera $INFEASIBLE "NOT feasible" "looks away from the circle" \
  "set flight.arc.direction: clockwise" -- scenario check "$data/ccw_side_camera.yaml"
expect ccw_side_camera_fixed $OK "feasible" -- \
  scenario check "$data/ccw_side_camera.yaml" --set flight.arc.direction=clockwise
expect ccw_side_camera_run $ESTIMATION "looks away from the circle" -- \
  run "$data/ccw_side_camera.yaml" --mode synthetic --out "$work/run_ccw"

expect goi_off_track $INFEASIBLE "NOT feasible" "the GOI is in view in 0 frames" \
  "outside the 640 x 480 image" "move the GOI nearer the track" -- \
  scenario check "$data/goi_off_track.yaml"
expect goi_off_track_run $ESTIMATION "the GOI is in view in 0 frames" -- \
  run "$data/goi_off_track.yaml" --out "$work/run_off_track"

expect small_tags $INFEASIBLE "NOT feasible" "detected in 0: 0.4 m tag is" \
  "below ~24 px for tag36h11" "set world.tags[0].size_m to at least" -- \
  scenario check "$data/small_tags.yaml"
expect small_tags_synthetic $OK "feasible" -- \
  scenario check "$data/small_tags.yaml" --mode synthetic
expect small_tags_run $ESTIMATION "detected in 0: 0.4 m tag is" "below ~24 px for tag36h11" -- \
  run "$data/small_tags.yaml" --out "$work/run_small"

# --- terrain in the way: a ridge hides the GOI (tests/cli/data/ridge_hides_goi.yaml)
ridge="$data/ridge_hides_goi.yaml"
expect ridge_some_frames $OK "feasible" "in view  hidden" \
  "the GOI is in view in 16 frames, hidden by terrain in 3" "at north -20.0 m, east 0.0 m" -- \
  scenario check "$ridge"
expect ridge_every_frame $INFEASIBLE "NOT feasible" \
  "the GOI is in view in 0 frames, hidden by terrain in 19" "fly higher (flight.altitude_m)" -- \
  scenario check "$ridge" --set world.ground.height_scale_m=0.0022
expect ridge_every_frame_run $ESTIMATION \
  "paper: FAILED (goi_never_in_view): the GOI is in view in 0 frames, hidden by terrain in 19" -- \
  run "$ridge" --set world.ground.height_scale_m=0.0022 --out "$work/run_ridge"

# --- bad input ---------------------------------------------------------------
expect missing_file $BAD_INPUT "cannot read the scenario file" -- scenario check "$work/none.yaml"
expect bad_override $BAD_INPUT "unknown key 'sigma_pxx'" -- \
  scenario check "$src/scenes/paper/overflight.yaml" --set sensors.sigma_pxx=1
expect rendered_without_world $BAD_INPUT "--mode rendered needs a world" -- \
  scenario check "$src/scenes/paper/overflight.yaml" --mode rendered
# A heightmap is read by the check (issue 16): a tag off the terrain, a missing file.
terrain="$src/scenes/tags/terrain_tags.yaml"
expect terrain_tag_off $BAD_INPUT "world.tags[1].down_m is -3.5 m but the terrain under its centre" \
  "set down_m: -3.24" -- scenario check "$terrain" --set 'world.tags[1].down_m=-3.5' \
  --set target.down_m=-3.5
expect terrain_missing_file $BAD_INPUT "no_such_map.png" -- \
  scenario check "$terrain" --set world.ground.file=no_such_map.png
expect unknown_template $BAD_INPUT "--template" -- scenario new --template spiral
expect out_in_missing_dir $BAD_INPUT "--out" -- \
  scenario new --template overflight --out "$work/no/such/dir/x.yaml"
cases=$((cases + 1))
if [ -e "$work/no" ]; then echo "FAIL out_in_missing_dir wrote"; failures=$((failures + 1)); else
  echo "ok   out_in_missing_dir_wrote_nothing"; fi

echo "$((cases - failures)) of $cases cases passed"
[ "$failures" -eq 0 ]
