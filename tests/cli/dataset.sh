#!/usr/bin/env bash
# Flight datasets end to end (docs/dataset-format.md): `geoloc run
# --export-dataset` writes a rendered flight as a dataset.
#   dataset.sh GEOLOC_BINARY SOURCE_DIR WORK_DIR
set -u
geoloc="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
py=/usr/bin/python3
failures=0
# Exit codes (app/exit_codes.h, README).
BAD_INPUT=2

fail() { echo "FAIL $*"; failures=$((failures + 1)); }
ok() { echo "ok   $*"; }

# run NAME WANT_RC -- geoloc args...: runs geoloc, logs to $work/NAME.log.
run() {
  local name="$1" want="$2"; shift 3
  timeout 300 "$geoloc" "$@" >"$work/$name.log" 2>&1
  local rc=$?
  if [ "$rc" -ne "$want" ]; then
    fail "$name: exit $rc, expected $want"; sed 's/^/    /' "$work/$name.log" | tail -8; return 1
  fi
  ok "$name (exit $rc)"
}

tags="$src/scenes/tags/overflight_tags.yaml"
# Small frames and one sample per pixel keep the rendering quick (a few s).
small=(--set camera.width_px=320 --set camera.height_px=240 --set render.spp=1)

# --- export ----------------------------------------------------------------------
run export 0 -- run "$tags" "${small[@]}" --out "$work/run" --export-dataset "$work/ds"
for f in dataset.yaml frames.csv navigation.csv camera_info.yaml frames/frame_000000.png; do
  [ -s "$work/ds/$f" ] || fail "export: $work/ds/$f missing"
done
# One frame line per frame flown, and the log at the GPS rate past the last frame.
if "$py" - "$work/ds" "$work/run/estimate.json" <<'EOF'; then ok "export: frames and log"; else fail "export: frames and log"; fi
import csv, json, sys
ds, est = sys.argv[1], json.load(open(sys.argv[2]))
rows = lambda f: [r for r in csv.reader(l for l in open(f) if not l.startswith('#'))]
frames, nav = rows(ds + '/frames.csv'), rows(ds + '/navigation.csv')
assert frames[0] == ['file', 'time_s'], frames[0]
assert len(frames) - 1 == est['frames'], (len(frames), est['frames'])
assert nav[0] == ['time_s', 'north_m', 'east_m', 'down_m', 'yaw_rad', 'pitch_rad', 'roll_rad'], nav[0]
assert float(nav[-1][0]) >= float(frames[-1][1]), 'the log ends before the last frame'
EOF
# The export is refused where it would overwrite an input or overlap --out,
# and in the synthetic mode (no frames), before anything is written.
run export_inside_out $BAD_INPUT -- run "$tags" "${small[@]}" --out "$work/o2" \
  --export-dataset "$work/o2/ds"
run export_synthetic $BAD_INPUT -- run "$tags" --mode synthetic --out "$work/o3" \
  --export-dataset "$work/ds3"
for p in "$work/o2" "$work/o3" "$work/ds3"; do [ -e "$p" ] && fail "$p was written"; done

if [ "$failures" -gt 0 ]; then echo "$failures dataset check(s) failed"; exit 1; fi
echo "all dataset checks passed"
