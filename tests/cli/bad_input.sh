#!/usr/bin/env bash
# Bad input to the geoloc command: each case must fail with a non-zero exit,
# a message that names what is wrong, and no output file that looks complete.
#   bad_input.sh GEOLOC_BINARY SOURCE_DIR WORK_DIR
set -u
geoloc="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
failures=0; cases=0

# expect_failure NAME MESSAGE_FRAGMENT OUT_DIR -- geoloc args...
expect_failure() {
  local name="$1" fragment="$2" out="$3"; shift 4
  cases=$((cases + 1))
  local log="$work/$name.log"
  "$geoloc" "$@" >"$log" 2>&1
  local rc=$?
  local ok=1
  if [ "$rc" -eq 0 ]; then echo "FAIL $name: exit 0"; ok=0; fi
  if ! grep -qF -- "$fragment" "$log"; then
    echo "FAIL $name: message lacks '$fragment':"; sed 's/^/    /' "$log"; ok=0
  fi
  if [ -n "$out" ] && [ -e "$out" ]; then
    if find "$out" -name 'estimate.json' -o -name 'report.md' -o -name '*.csv' | grep -q .; then
      echo "FAIL $name: $out holds output files:"; find "$out" | sed 's/^/    /'; ok=0
    fi
  fi
  if [ "$ok" -eq 1 ]; then echo "ok   $name (exit $rc)"; else failures=$((failures + 1)); fi
}

paper="$src/scenes/paper/overflight.yaml"
expect_failure goi_never_in_view "GOI" "$work/out1" -- \
  run "$paper" --out "$work/out1" --set goi.east_m=400
expect_failure target_never_seen "target" "$work/out2" -- \
  run "$paper" --out "$work/out2" --set target.east_m=500
expect_failure unknown_key_override "did you mean 'sigma_px'" "$work/out3" -- \
  run "$paper" --out "$work/out3" --set sensors.sigma_pxx=1
printf 'maneuver: overflight\ncamera:\n  mount: forward\n  width_px: 640\n  height_px: 480\n  fov_deg: 30\n  sigma_px: 3\n' >"$work/bad_key.yaml"
expect_failure unknown_key_in_file "bad_key.yaml:7: unknown key 'sigma_px'" "" -- \
  montecarlo "$work/bad_key.yaml"
expect_failure negative_speed "flight.speed_mps must be > 0" "" -- \
  montecarlo "$paper" --set flight.speed_mps=-1
expect_failure zero_runs "--runs must be >= 1" "" -- montecarlo "$paper" --runs 0
expect_failure rendered_without_world "world" "$work/out4" -- \
  run "$paper" --mode rendered --out "$work/out4"
# A tag id that the family does not have.
sed -e 's#\.\./\.\./assets/#'"$src"'/assets/#g' -e 's/id: 0, size_m: 1.5/id: 99999, size_m: 1.5/' \
  "$src/scenes/tags/overflight_tags.yaml" >"$work/bad_id.yaml"
expect_failure tag_id_outside_family "99999" "$work/out5" -- \
  run "$work/bad_id.yaml" --out "$work/out5"

expect_failure detector_out_of_range "detector.quad_decimate must be in [1, 16]" "$work/out6" -- \
  run "$src/scenes/tags/overflight_tags.yaml" --out "$work/out6" --set detector.quad_decimate=0.5

expect_failure check_zero_threads "--threads: threads must be >= 1" "" -- check --threads 0
expect_failure check_missing_ground "--ground" "" -- check --ground "$work/no_such_texture.png"
echo "$((cases - failures)) passed, $failures failed"
[ "$failures" -eq 0 ]
