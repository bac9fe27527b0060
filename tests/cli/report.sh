#!/usr/bin/env bash
# report.html in a browser: geoloc run (rendered; a scenario name that
# holds "</script>"), geoloc sweep (one axis, synthetic, at two thread
# counts; a grid; a rendered point), geoloc budget and geoloc estimate (the
# example dataset) each write a report
# that headless Chromium opens (web/check_report.mjs, playwright-core) with
#  * no console error, no uncaught exception and no request off the file
#    (the page loads nothing: it works offline), and no http(s) src/href;
#  * every figure drawn: an SVG with marks, and a screenshot of its region
#    that is not one colour (oiiotool --stats);
#  * as many marks as the data points the other outputs list (detections.csv,
#    estimate.json, sweep.csv, budget.csv);
#  * the same bytes for one thread and two; under 5 MB.
#   report.sh GEOLOC_BINARY SOURCE_DIR WORK_DIR
# Exits 77 (ctest: skipped) when chromium is not installed.
set -u
geoloc="$1"; src="$2"; work="$3"
chromium="${CHROMIUM:-/usr/bin/chromium}"
if [ ! -x "$chromium" ]; then
  echo "report.sh: SKIPPED: $chromium is not installed (scripts/install-deps.sh installs it)"
  exit 77
fi
if [ ! -d "$src/web/node_modules/playwright-core" ]; then
  echo "report.sh: FAIL: $src/web/node_modules/playwright-core is missing; run scripts/install-deps.sh"
  exit 1
fi
rm -rf "$work"; mkdir -p "$work"
failures=0; checks=0
check() {  # check NAME CONDITION-EXIT-CODE MESSAGE
  checks=$((checks + 1))
  if [ "$2" -eq 0 ]; then echo "ok   $1"; else echo "FAIL $1: $3"; failures=$((failures + 1)); fi
}

# browse NAME DIR EXPECTED-PYTHON: opens DIR/report.html and checks it; the
# python expression EXPECTED maps figure id -> {mark name: count} from DIR's files.
browse() {
  local name="$1" dir="$2" expected="$3" shots="$work/shots_$1"
  mkdir -p "$shots"
  timeout 180 node "$src/web/check_report.mjs" "$dir/report.html" "$shots" >"$shots/log" 2>&1
  check "$name: chromium opened report.html" $? "$(tail -5 "$shots/log")"
  local bytes; bytes=$(stat -c %s "$dir/report.html")
  [ "$bytes" -lt 5000000 ]; check "$name: report.html under 5 MB" $? "$bytes bytes"
  ! grep -Eqi '(src|href)[[:space:]]*=[[:space:]]*"?https?:' "$dir/report.html"
  check "$name: no http(s) src or href" $? "$(grep -Eoi '(src|href)=.?https?:[^ ]{0,40}' "$dir/report.html" | head -3)"
  python3 - "$shots" "$dir" "$name" <<PY
import csv, json, os, subprocess, sys
shots, d, name = sys.argv[1:4]
r = json.load(open(os.path.join(shots, "result.json")))
def rows(f):
    return list(csv.DictReader(open(os.path.join(d, f))))
expected = $expected
bad = []
if r["console_errors"] or r["page_errors"]:
    bad.append("console: %s %s" % (r["console_errors"][:3], r["page_errors"][:3]))
if r["requests"]:
    bad.append("requests: %s" % r["requests"][:3])
if not r["figures"]:
    bad.append("no figure")
for f in r["figures"]:
    total = sum(f["marks"].values())
    if f["failed"] or total == 0:
        bad.append("%s not drawn (%s %s)" % (f["id"], f["text"][:100], f["marks"]))
    stats = subprocess.run(["oiiotool", "--stats", os.path.join(shots, f["id"] + ".png")],
                           capture_output=True, text=True).stdout
    if "Constant: No" not in stats:
        bad.append("%s: its screenshot is one colour" % f["id"])
    for mark, n in expected.get(f["id"], {}).items():
        if f["marks"].get(mark) != n:
            bad.append("%s: %s marks %s, expected %d" % (f["id"], mark, f["marks"].get(mark), n))
missing = set(expected) - {f["id"] for f in r["figures"]}
if missing:
    bad.append("figures missing: %s" % sorted(missing))
print("%s: %d figures: %s" % (name, len(r["figures"]), " ".join(f["id"] for f in r["figures"])))
for b in bad:
    print("   ", b)
sys.exit(1 if bad else 0)
PY
  check "$name: every figure drawn, marks as the data, no console error, offline" $? "see above"
}

# 1. geoloc run, rendered, with a hostile name (escaped: the title reads it back).
hostile='</script><script>window.hit=1</script>&amp;'
"$geoloc" run "$src/scenes/tags/overflight_tags.yaml" --threads 2 --set "name=$hostile" \
  --out "$work/run" >"$work/run.log" 2>&1
check "geoloc run (rendered)" $? "$(tail -3 "$work/run.log")"
browse run "$work/run" '{
  "detection-error": {"mark-symbol": sum(1 for x in rows("detections.csv") if x["error_px"])},
  "top-view": {"point_marks": 3 + sum(1 for m in json.load(open(os.path.join(d, "estimate.json")))["methods"].values() if m["ok"])},
  "target-zoom": {"ellipse_marks": 1 if json.load(open(os.path.join(d, "estimate.json")))["methods"]["joint_fused"]["ok"] else 0},
}'
python3 -c "
import json, sys
r = json.load(open('$work/shots_run/result.json'))
frames = [f for f in r['figures'] if f['id'].startswith('frame-')]
ok = r['title'] == 'geoloc run: ' + sys.argv[1] and len(frames) >= 2 and all(
    f['marks'].get('frame_marks') == 1 and f['marks'].get('corners_marks', 0) >= 1 for f in frames)
print('title', repr(r['title']), 'frames', [f['id'] for f in frames])
sys.exit(0 if ok else 1)" "$hostile"
check "run: the title is the name as typed; frames drawn as an image with corners" $? "see above"

# 2. A sweep, at one and two threads: the same report.
sweep() {
  "$geoloc" sweep "$src/scenes/paper/overflight.yaml" --vary sensors.sigma_px=0.5,1,2 --runs 6 "$@"
}
sweep --threads 1 --out "$work/sweep1" >"$work/sweep1.log" 2>&1
check "geoloc sweep --threads 1" $? "$(tail -3 "$work/sweep1.log")"
sweep --threads 2 --out "$work/sweep2" >"$work/sweep2.log" 2>&1
check "geoloc sweep --threads 2" $? "$(tail -3 "$work/sweep2.log")"
cmp -s "$work/sweep1/report.html" "$work/sweep2/report.html"
check "sweep: report.html the same for 1 and 2 threads" $? "they differ"
curves='{("curve-" + q.replace("_", "-")): {"rms_points_marks": sum(1 for x in rows("sweep.csv") if x["quantity"] == q and x["rms"])} for q in ("horizontal_m", "up_m", "h_m", "yaw_bias_deg")}'
browse sweep "$work/sweep2" "$curves"

# 3. A grid: one curve per value of the second key, a column per method.
"$geoloc" sweep "$src/scenes/paper/overflight.yaml" --vary sensors.sigma_px=0.5,2 \
  --vary sensors.sigma_yaw_deg=0.5,1,2 --runs 4 --threads 2 --out "$work/grid" >"$work/grid.log" 2>&1
check "geoloc sweep (grid)" $? "$(tail -3 "$work/grid.log")"
browse grid "$work/grid" "$curves"

# 4. Rendered points: the detection statistics (two points of two runs, at 2 Hz).
"$geoloc" sweep "$src/scenes/tags/overflight_tags.yaml" --mode rendered --set camera.frame_rate_hz=2 \
  --vary render.noise.read_noise_e=5,30 --runs 1 --threads 2 --out "$work/rendered" \
  >"$work/rendered.log" 2>&1
check "geoloc sweep (rendered)" $? "$(tail -3 "$work/rendered.log")"
browse rendered "$work/rendered" '{
  "detection-rate": {"mark-rect": sum(1 for x in rows("sweep.csv") if x["quantity"] in ("goi_detection_rate", "target_detection_rate") and x["mean"])},
  "detection-error": {"mark-rect": 2 * sum(1 for x in rows("sweep.csv") if x["quantity"] == "error_px" and x["rms"])},
}'

# 5. A budget: bars per source (and all, and their sum) per method.
"$geoloc" budget "$src/scenes/paper/overflight.yaml" --runs 6 --threads 2 --out "$work/budget" \
  >"$work/budget.log" 2>&1
check "geoloc budget" $? "$(tail -3 "$work/budget.log")"
browse budget "$work/budget" '{("budget-" + q.replace("_", "-")): {"bars_marks": sum(1 for x in rows("budget.csv") if x["quantity"] == q)} for q in ("horizontal_m", "up_m", "h_m", "yaw_bias_deg")}'

# 6. geoloc estimate on the bundled example dataset: recorded frames, their crops.
"$geoloc" estimate "$src/scenes/datasets/overflight-small" --out "$work/estimate" \
  >"$work/estimate.log" 2>&1
check "geoloc estimate (example dataset)" $? "$(tail -3 "$work/estimate.log")"
browse estimate "$work/estimate" '{}'
python3 -c "
import json, sys
r = json.load(open('$work/shots_estimate/result.json'))
frames = [f for f in r['figures'] if f['id'].startswith('frame-')]
ids = [f['id'] for f in r['figures']]
print('figures', ids)
sys.exit(0 if 'top-view' in ids and len(frames) >= 2 and all(
    f['marks'].get('frame_marks') == 1 for f in frames) else 1)"
check "estimate: the top view and the recorded frames drawn" $? "see above"

echo "report.sh: $checks checks, $failures failed"
[ "$failures" -eq 0 ]
