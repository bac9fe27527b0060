#!/usr/bin/env bash
# Flight datasets end to end (docs/dataset-format.md): `geoloc run
# --export-dataset` writes a rendered flight as a dataset; `geoloc estimate`
# on it gives run's delta psi, h and every target estimate (to 1e-9; in fact
# the same bits), also with the camera given as OpenCV FileStorage YAML;
# bad datasets fail with the file, line and column and no output; a time
# offset put into a dataset is found, and --time-offset removes its effect;
# the bundled example estimates; a rendered run traces tag windows unless an
# output needs whole frames, with full frames' estimates.
#   dataset.sh GEOLOC_BINARY SOURCE_DIR WORK_DIR
set -u
geoloc="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
py=/usr/bin/python3
failures=0
# Exit codes (app/exit_codes.h, README).
BAD_INPUT=2; ESTIMATION=3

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

# same_estimates NAME A.json B.json: every method's delta psi, h and target
# in A and B agree to 1e-9 (and some method located the target).
same_estimates() {
  if "$py" - "$2" "$3" <<'EOF'; then ok "$1: delta psi, h, targets agree to 1e-9"; else fail "$1"; fi
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
assert a['methods'].keys() == b['methods'].keys(), (a['methods'].keys(), b['methods'].keys())
assert any(m['ok'] for m in a['methods'].values()), 'no method succeeded'
worst = 0.0
for name, m in a['methods'].items():
    n = b['methods'][name]
    assert m['ok'] == n['ok'], name
    if not m['ok']:
        continue
    pairs = list(zip(m['target_in_nav_m'], n['target_in_nav_m']))
    for key in ('yaw_bias_deg', 'h_m'):
        if key in m:
            pairs.append((m[key], n[key]))
    for x, y in pairs:
        worst = max(worst, abs(x - y))
        assert abs(x - y) <= 1e-9, (name, x, y)
print('    largest difference %g' % worst)
EOF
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
# The export is refused where it would overlap --out, and in the synthetic
# mode (no frames), before anything is written.
run export_inside_out $BAD_INPUT -- run "$tags" "${small[@]}" --out "$work/o2" \
  --export-dataset "$work/o2/ds"
run export_synthetic $BAD_INPUT -- run "$tags" --mode synthetic --out "$work/o3" \
  --export-dataset "$work/ds3"
for p in "$work/o2" "$work/o3" "$work/ds3"; do [ -e "$p" ] && fail "$p was written"; done

# --- a gimbal's export: its reported angles in the log, run's results back --------------
gimbal="$src/scenes/tags/gimbal_tags.yaml"
run export_gimbal 0 -- run "$gimbal" "${small[@]}" --out "$work/run_g" --export-dataset "$work/ds_g"
head -2 "$work/ds_g/navigation.csv" | grep -q "gimbal_pan_deg,gimbal_tilt_deg" ||
  fail "export_gimbal: navigation.csv has no gimbal columns"
run estimate_gimbal 0 -- estimate "$work/ds_g" --out "$work/est_g"
same_estimates estimate_gimbal "$work/run_g/estimate.json" "$work/est_g/estimate.json"
if cmp -s "$work/run_g/measurements.csv" "$work/est_g/measurements.csv"; then
  ok "estimate_gimbal: measurements.csv as run's"
else
  fail "estimate_gimbal: measurements.csv differs from run's"
fi

# --- a fixed mount off the presets: azimuth and roll in the manifest, run's results back ---
run export_fixed 0 -- run "$tags" "${small[@]}" --set camera.mount=fixed --set camera.azimuth_deg=8 \
  --set camera.roll_deg=3 --out "$work/run_f" --export-dataset "$work/ds_f"
grep -q "azimuth_deg: 8" "$work/ds_f/dataset.yaml" || fail "export_fixed: no azimuth in dataset.yaml"
run estimate_fixed 0 -- estimate "$work/ds_f" --out "$work/est_f"
same_estimates estimate_fixed "$work/run_f/estimate.json" "$work/est_f/estimate.json"

# --- estimate on the export: run's results -------------------------------------------
run estimate 0 -- estimate "$work/ds" --out "$work/est"
same_estimates estimate "$work/run/estimate.json" "$work/est/estimate.json"
# The same measurements, line for line: the frames matched to the log by
# time give run's navigation states, the detector run's pixels.
if cmp -s "$work/run/measurements.csv" "$work/est/measurements.csv"; then
  ok "estimate: measurements.csv is run's"
else
  fail "estimate: measurements.csv differs from run's"
  diff "$work/run/measurements.csv" "$work/est/measurements.csv" | head -5
fi
grep -q "warning" "$work/estimate.log" && fail "estimate: a time offset warning on a dataset without one"
# The camera as OpenCV FileStorage YAML, written here from the exported
# camera_info's numbers: the same camera, the same results.
"$py" - "$work/ds/camera_info.yaml" "$work/opencv.yaml" <<'EOF'
import re, sys
text = open(sys.argv[1]).read()
data = lambda key: re.search(key + r':\n  rows: \d+\n  cols: \d+\n  data: \[([^]]*)\]', text).group(1)
size = lambda key: re.search(key + r': (\d+)', text).group(1)
open(sys.argv[2], 'w').write(
    '%YAML:1.0\n---\n'
    'image_width: ' + size('image_width') + '\nimage_height: ' + size('image_height') + '\n'
    'camera_matrix: !!opencv-matrix\n   rows: 3\n   cols: 3\n   dt: d\n'
    '   data: [ ' + data('camera_matrix') + ' ]\n'
    'distortion_coefficients: !!opencv-matrix\n   rows: 5\n   cols: 1\n   dt: d\n'
    '   data: [ ' + data('distortion_coefficients') + ' ]\n')
EOF
run estimate_opencv_camera 0 -- estimate "$work/ds" --camera "$work/opencv.yaml" --out "$work/est_cv"
same_estimates estimate_opencv_camera "$work/run/estimate.json" "$work/est_cv/estimate.json"
# --expect and --junit as run has them.
run estimate_expect 0 -- estimate "$work/ds" --out "$work/est_x" --junit "$work/est.xml" \
  --expect 'paper.ok == 1' --expect 'joint_fused.horizontal_error_m < 100'
if "$py" -c "import sys, xml.etree.ElementTree as E; s = E.parse(sys.argv[1]).getroot()[0]
assert s.get('name') == 'geoloc estimate' and s.get('tests') == '2' and s.get('failures') == '0'" \
  "$work/est.xml"; then ok "estimate: JUnit report"; else fail "estimate: JUnit report"; fi

# --- a dataset without truth: estimates, nothing scored ---------------------------------
rm -rf "$work/ds_notruth"; cp -r "$work/ds" "$work/ds_notruth"
"$py" - "$work/ds_notruth/dataset.yaml" <<'EOF'
import sys
p = sys.argv[1]
lines = open(p).read().split('\n')
cut = next(i for i, l in enumerate(lines) if l.startswith('truth:'))
text = '\n'.join(lines[:cut]) + '\n'
open(p, 'w').write(text.replace('methods: [usual, terrain, paper, joint, joint_fused]',
                                'methods: [paper, joint, joint_fused]'))
EOF
run estimate_no_truth 0 -- estimate "$work/ds_notruth" --out "$work/est_nt"
if "$py" - "$work/est_nt/estimate.json" "$work/est/estimate.json" <<'EOF'; then ok "no truth: the same estimates, no errors"; else fail "no truth"; fi
import json, sys
a, b = (json.load(open(f)) for f in sys.argv[1:3])
assert 'truth' not in a
for name, m in a['methods'].items():
    assert m['ok'] and 'target_error_ned_m' not in m and 'h_error_m' not in m, name
    assert m['target_in_nav_m'] == b['methods'][name]['target_in_nav_m'], name
EOF
run expect_without_truth $BAD_INPUT -- estimate "$work/ds_notruth" --out "$work/est_nt2" \
  --expect 'paper.horizontal_error_m < 5'
grep -q "the dataset has no truth.goi and truth.target" "$work/expect_without_truth.log" ||
  fail "expect_without_truth: message"
[ -e "$work/est_nt2" ] && fail "expect_without_truth: $work/est_nt2 was written"

# --- bad datasets: file, line and column, exit 2 and no output --------------------------
# (a GOI no frame shows: exit 3 and a report marked FAILED, as run writes)
# bad NAME WANT_RC FRAGMENT DATASET_DIR
bad() {
  local name="$1" want="$2" fragment="$3" dir="$4"
  run "$name" "$want" -- estimate "$dir" --out "$work/out_$name" || return
  if ! grep -qF -- "$fragment" "$work/$name.log"; then
    fail "$name: message lacks '$fragment':"; sed 's/^/    /' "$work/$name.log" | tail -3
  fi
  if [ "$want" -eq "$BAD_INPUT" ] && [ -e "$work/out_$name" ]; then fail "$name: --out was written"; fi
  if [ "$want" -eq "$ESTIMATION" ] && { [ -e "$work/out_$name/estimate.json" ] ||
      ! grep -q FAILED "$work/out_$name/report.md"; }; then
    fail "$name: not a report marked FAILED without estimate.json"
  fi
  if find "$work" -name '*.tmp.*' -o -name '.*.staging-*' | grep -q .; then
    fail "$name: temporaries left"
  fi
}
variant() { rm -rf "$work/$1"; cp -r "$work/ds" "$work/$1"; }

variant short_log   # the log ends 5 s before the last frame
"$py" -c "import sys; p = sys.argv[1]; l = open(p).readlines(); open(p, 'w').writelines(l[:-20])" \
  "$work/short_log/navigation.csv"
bad no_navigation_near $BAD_INPUT "frames.csv:118:1: frame frames/frame_000115.png at time_s 28.75 has no navigation record near it: $work/short_log/navigation.csv spans time_s 0 to 28.5 (lines 3 to 117)" "$work/short_log"

variant no_pitch    # the log lacks its pitch column
"$py" -c "
import sys
p, out = sys.argv[1], []
for l in open(p):
    f = l.rstrip('\n').split(',')
    out.append(l if l.startswith('#') else ','.join(f[:5] + f[6:]) + '\n')
open(p, 'w').writelines(out)" "$work/no_pitch/navigation.csv"
bad missing_column $BAD_INPUT "navigation.csv:2:1: missing column 'pitch_deg' (or pitch_rad)" "$work/no_pitch"

variant backwards   # two records swapped
"$py" -c "
import sys
p = sys.argv[1]; l = open(p).readlines(); l[10], l[11] = l[11], l[10]
open(p, 'w').writelines(l)" "$work/backwards/navigation.csv"
bad time_backwards $BAD_INPUT "navigation.csv:12:1: time_s 2 is before the previous record's 2.25 (line 11): time runs backwards" "$work/backwards"

variant wrong_size  # the calibration of the full-size camera
sed -i 's/^image_width: 320/image_width: 640/; s/^image_height: 240/image_height: 480/' \
  "$work/wrong_size/camera_info.yaml"
bad calibration_size $BAD_INPUT "frames.csv:3:1: frame frames/frame_000000.png is 320 x 240 pixels, but the calibration $work/wrong_size/camera_info.yaml:1:1 is for 640 x 480" "$work/wrong_size"

variant truncated   # a frame cut short: its header reads, its pixels do not
head -c 2000 "$work/ds/frames/frame_000040.png" >"$work/truncated/frames/frame_000040.png"
bad undecodable_frame $BAD_INPUT "frames.csv:43:1: frame frames/frame_000040.png: $work/truncated/frames/frame_000040.png: cannot decode the image" "$work/truncated"

variant no_goi      # the GOI's tag id is one no frame shows
sed -i 's/id: 0, size_m: 1.5, role: goi/id: 17, size_m: 1.5, role: goi/' "$work/no_goi/dataset.yaml"
bad goi_never_seen $ESTIMATION "no frame shows the GOI: its tag (tag36h11 id 17, $work/no_goi/dataset.yaml:" "$work/no_goi"

# --- a time offset: found by the warning, removed by --time-offset ----------------------
# Navigation noise small enough for 0.25 s (0.86 m along the track) to show
# in 17 GOI bearings: the check compares them with the GOI's truth.
quiet=(--set sensors.sigma_horizontal_m=0.05 --set sensors.sigma_baro_m=0.05
       --set sensors.sigma_yaw_deg=0.1 --set sensors.sigma_pitch_deg=0.1
       --set sensors.sigma_roll_deg=0.1)
run export_quiet 0 -- run "$tags" "${small[@]}" "${quiet[@]}" --out "$work/run_q" \
  --export-dataset "$work/ds_q"
run estimate_quiet 0 -- estimate "$work/ds_q" --out "$work/est_q"
grep -q "warning" "$work/estimate_quiet.log" && fail "estimate_quiet: a time offset warning on a dataset without one"
rm -rf "$work/ds_late"; cp -r "$work/ds_q" "$work/ds_late"
# The camera's clock 0.25 s late: every frames.csv time + 0.25 s, and the
# shot time, which is on that clock.
"$py" - "$work/ds_late" <<'EOF'
import re, sys
p, out = sys.argv[1] + '/frames.csv', []
for line in open(p):
    if line.startswith('#') or line.startswith('file,'):
        out.append(line)
    else:
        name, t = line.strip().split(',')
        out.append('%s,%r\n' % (name, float(t) + 0.25))
open(p, 'w').writelines(out)
m = sys.argv[1] + '/dataset.yaml'
text = open(m).read()
shot = float(re.search(r'^shot_time_s: (.*)$', text, re.M).group(1))
open(m, 'w').write(re.sub(r'^shot_time_s: .*$', 'shot_time_s: %r' % (shot + 0.25), text, flags=re.M))
EOF
run estimate_late 0 -- estimate "$work/ds_late" --out "$work/est_late"
found=$(sed -n 's/.*rerun with --time-offset \([-0-9.e+]*\).*/\1/p' "$work/estimate_late.log")
if [ -n "$found" ] && "$py" -c "import sys; assert abs(float(sys.argv[1]) + 0.25) <= 0.25" "$found"; then
  ok "time offset: the warning finds $found s for -0.25 s (within one frame period, 0.25 s)"
else
  fail "time offset: warning '$found'"; grep -i offset "$work/estimate_late.log" | sed 's/^/    /'
fi
run estimate_corrected 0 -- estimate "$work/ds_late" --time-offset -0.25 --out "$work/est_corr"
same_estimates time_offset_removed "$work/est_q/estimate.json" "$work/est_corr/estimate.json"
grep -q "warning" "$work/estimate_corrected.log" && fail "estimate_corrected: still warns"

# --- the bundled example: a WGS84 log in degrees, ROS camera_info, and the
# maneuver, the log's rate and the speed left to the track ---------------------------------
run example 0 -- estimate "$src/scenes/datasets/overflight-small" --out "$work/est_example" \
  --expect 'paper.ok == 1' --expect 'paper.abs_h_error_m < 2'
if "$py" - "$work/est_example/estimate.json" <<'EOF'; then ok "example: taken from the track"; else fail "example"; fi
import json, sys
d = json.load(open(sys.argv[1]))['dataset']
assert d['maneuver'] == 'overflight' and d['maneuver_source'].startswith('from the track'), d
assert d['navigation_rate_hz'] == 4 and d['calibration_format'] == 'ros_camera_info', d
assert abs(d['speed_mps'] - 3.44) < 0.05, d['speed_mps']
EOF

# --- geoloc run's tag windows: without --save-frames or --export-dataset a
# rendered run traces only the windows around the tags (render.region: tags;
# the rule: tests/harness/run_render_region_test.cpp). Its report.html frame
# crops (taken around the tags, inside the windows), detections,
# measurements, targets and estimate.json (but for source_revision) are those
# of full frames ---------------------------------------------------------------
run windows 0 -- run "$tags" "${small[@]}" --out "$work/win"
run windows_full 0 -- run "$tags" "${small[@]}" --set render.region=full --out "$work/win_full"
if "$py" - "$work/win" "$work/win_full" <<'EOF'; then ok "run: tag windows give full frames' outputs"; else fail "run: tag windows"; fi
import json, os, re, sys
win, full = sys.argv[1:3]
def crops(d):
    html = open(os.path.join(d, 'report.html')).read()
    return re.findall(r'data:image/png;base64,[A-Za-z0-9+/=]+', html)
assert len(crops(win)) >= 2, 'report.html shows no frame'
assert crops(win) == crops(full), 'the frame crops differ from full frames'
for f in ('detections.csv', 'measurements.csv', 'targets.csv'):
    assert open(os.path.join(win, f)).read() == open(os.path.join(full, f)).read(), f
def estimate(d):
    j = json.load(open(os.path.join(d, 'estimate.json')))
    j.pop('source_revision')
    return j
assert estimate(win) == estimate(full), 'estimate.json differs from full frames'
EOF

if [ "$failures" -gt 0 ]; then echo "$failures dataset check(s) failed"; exit 1; fi
echo "all dataset checks passed"
