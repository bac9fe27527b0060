#!/usr/bin/env bash
# The files of `geoloc run` that other tools read, read back by real parsers:
# estimate.geojson by python3-geojson (is_valid) and RFC 7946 checks,
# estimate.kml, target.cot.xml and the --junit report by
# xml.etree.ElementTree; --expect's exit codes; --version. docs/outputs.md
# documents the files.
#   exports.sh GEOLOC_BINARY SOURCE_DIR WORK_DIR
set -u
geoloc="$1"; src="$2"; work="$3"
rm -rf "$work"; mkdir -p "$work"
# The system interpreter, where Debian's python3-geojson is installed
# (scripts/install-deps.sh), whatever python3 comes first on PATH.
py=/usr/bin/python3
failures=0
# Exit codes (app/exit_codes.h, README).
BAD_INPUT=2; EXPECTATION=6
scenario="$src/scenes/paper/overflight.yaml"

fail() { echo "FAIL $*"; failures=$((failures + 1)); }
ok() { echo "ok   $*"; }

# run NAME WANT_RC -- geoloc args...: runs geoloc, logs to $work/NAME.log.
run() {
  local name="$1" want="$2"; shift 3
  timeout 120 "$geoloc" "$@" >"$work/$name.log" 2>&1
  local rc=$?
  if [ "$rc" -ne "$want" ]; then
    fail "$name: exit $rc, expected $want"; sed 's/^/    /' "$work/$name.log" | tail -8; return 1
  fi
  ok "$name (exit $rc)"
}

if ! "$py" -c 'import geojson' 2>/dev/null; then
  fail "python3-geojson is missing: run scripts/install-deps.sh"
  exit 1
fi

# --- --version ----------------------------------------------------------------
if "$geoloc" --version >"$work/version.log" 2>&1 &&
   grep -qE '^geoloc [0-9]+\.[0-9]+\.[0-9]+ \(.+\)$' "$work/version.log"; then
  ok "version: $(cat "$work/version.log")"
else
  fail "version: '$(cat "$work/version.log")'"
fi

# --- a run with passing expectations ------------------------------------------
out="$work/out"
# An --expect before the scenario must not swallow it.
passing=(--expect 'joint_fused.horizontal_error_m < 100' "$scenario" --mode synthetic
         --expect 'paper.ok == 1' --expect 'paper.abs_yaw_bias_error_deg <= 90')
run pass 0 -- run "${passing[@]}" --out "$out" --junit "$work/pass.xml"
for f in estimate.geojson estimate.kml target.cot.xml estimate.json; do
  [ -s "$out/$f" ] || fail "pass: $out/$f missing"
done

# The checks of all four files, in one interpreter: exit 1 with a message
# per broken rule.
if "$py" - "$out" "$work/pass.xml" <<'EOF'; then ok "geojson, kml, cot, junit parse and agree"; else fail "exports"; fi
import datetime, json, math, sys
import xml.etree.ElementTree as ET
import geojson

out, junit_path = sys.argv[1], sys.argv[2]
errors = []
def check(cond, what):
    if not cond:
        errors.append(what)

est = json.load(open(out + "/estimate.json"))
methods = {k: v for k, v in est["methods"].items() if v["ok"]}

# GeoJSON: the python3-geojson validator, then RFC 7946's rules.
text = open(out + "/estimate.geojson").read()
obj = geojson.loads(text)
check(obj.is_valid, "geojson is_valid: %s" % (obj.errors(),))
fc = json.loads(text)
check(set(fc) == {"type", "features"}, "FeatureCollection members %s" % sorted(fc))
check("crs" not in text, "a crs member (RFC 7946 forbids it)")
points = {}
for f in fc["features"]:
    check(set(f) == {"type", "geometry", "properties"}, "Feature members %s" % sorted(f))
    g = f["geometry"]
    coords = g["coordinates"] if g["type"] == "LineString" else [g["coordinates"]]
    for lon, lat, h in coords:
        check(-180 <= lon <= 180 and -90 <= lat <= 90, "position out of range %s" % [lon, lat])
        # [longitude, latitude]: the paper's origin is at lat 1.3, lon 103.8.
        check(abs(lon - 103.7764) < 0.01 and abs(lat - 1.2966) < 0.01, "swapped %s" % [lon, lat])
    p = f["properties"]
    if p["role"] == "target_estimate":
        points[p["method"]] = (g["coordinates"], p)
check(set(points) == set(methods), "estimates %s vs %s" % (sorted(points), sorted(methods)))
for name, (c, p) in points.items():
    w = methods[name]["target_wgs84"]
    check(abs(c[0] - w["longitude_deg"]) < 1e-9 and abs(c[1] - w["latitude_deg"]) < 1e-9
          and abs(c[2] - w["height_m"]) < 1e-6, "%s point vs estimate.json" % name)
    check(p["error_ned_m"] == methods[name]["target_error_ned_m"], "%s error" % name)
fused = points["joint_fused"][1]
check("error_ellipse" in fused and fused["ce90_m"] > 0, "joint_fused has no ellipse")
check(fused["error_ellipse"]["semi_major_m"] >= fused["error_ellipse"]["semi_minor_m"], "axes")
check(0 <= fused["error_ellipse"]["orientation_deg"] < 180, "orientation")

# KML 2.2.
ns = {"k": "http://www.opengis.net/kml/2.2"}
kml = ET.parse(out + "/estimate.kml").getroot()
check(kml.tag == "{http://www.opengis.net/kml/2.2}kml", "kml root %s" % kml.tag)
doc = kml.find("k:Document", ns)
check("ellipsoidal" in doc.find("k:description", ns).text, "kml: no ellipsoidal-height note")
marks = {m.get("id"): m for m in doc.findall("k:Placemark", ns)}
line = marks["flight_track"].find("k:LineString", ns)
check(line.find("k:altitudeMode", ns).text == "absolute", "track altitudeMode")
check(len(line.find("k:coordinates", ns).text.split()) == est["frames"], "track length")
for name in methods:
    pt = marks["estimate_" + name].find("k:Point", ns)
    lon, lat, h = map(float, pt.find("k:coordinates", ns).text.split(","))
    w = methods[name]["target_wgs84"]
    check(abs(lon - w["longitude_deg"]) < 1e-9 and abs(lat - w["latitude_deg"]) < 1e-9
          and abs(h - w["height_m"]) < 1e-3, "kml %s point" % name)
    check(pt.find("k:altitudeMode", ns).text == "absolute", "kml %s altitudeMode" % name)
for name in ("truth_goi", "truth_target"):
    check(name in marks, "kml lacks " + name)

# Cursor-on-Target 2.0: the joint_fused estimate with CE90/LE90.
ev = ET.parse(out + "/target.cot.xml").getroot()
check(ev.tag == "event" and ev.get("version") == "2.0", "cot root")
check(ev.get("type") in ("a-u-G", "a-h-G") and ev.get("how") == "m-g", "cot type/how")
check(ev.get("uid"), "cot uid")
times = {}
for k in ("time", "start", "stale"):
    times[k] = datetime.datetime.strptime(ev.get(k), "%Y-%m-%dT%H:%M:%S.%fZ")
    check(times[k].year == 2000, "cot %s is not the simulated epoch" % k)
check(times["time"] <= times["stale"] and times["start"] <= times["stale"], "cot stale first")
pt = ev.find("point")
w = methods["joint_fused"]["target_wgs84"]
check(abs(float(pt.get("lat")) - w["latitude_deg"]) < 1e-8, "cot lat")
check(abs(float(pt.get("lon")) - w["longitude_deg"]) < 1e-8, "cot lon")
check(abs(float(pt.get("hae")) - w["height_m"]) < 1e-3, "cot hae")
check(abs(float(pt.get("ce")) - fused["ce90_m"]) < 1e-3, "cot ce vs geojson ce90_m")
check(abs(float(pt.get("le")) - fused["le90_m"]) < 1e-3, "cot le vs geojson le90_m")

# JUnit: three passing testcases.
suite = ET.parse(junit_path).getroot().find("testsuite")
check(suite.get("name") == "geoloc run", "junit suite name")
cases = suite.findall("testcase")
check(len(cases) == 3 and suite.get("tests") == "3" and suite.get("failures") == "0", "junit counts")
check(all(c.find("failure") is None for c in cases), "junit: a passing case failed")

for e in errors:
    print("   ", e)
sys.exit(1 if errors else 0)
EOF

# --- the same scenario and seed give the same bytes -----------------------------
run again 0 -- run "${passing[@]}" --out "$work/again" --junit "$work/again.xml"
for f in estimate.geojson estimate.kml target.cot.xml estimate.json; do
  cmp -s "$out/$f" "$work/again/$f" || fail "deterministic: $f differs between two runs"
done
cmp -s "$work/pass.xml" "$work/again.xml" || fail "deterministic: the JUnit reports differ"

# --- a failing expectation: exit 6, a failed testcase with the measured value ---
run expect_fails $EXPECTATION -- run "$scenario" --mode synthetic --out "$work/fails" \
  --junit "$work/fails.xml" --expect 'joint_fused.horizontal_error_m < 0.001' \
  --expect 'paper.ok == 1'
grep -q "FAIL joint_fused.horizontal_error_m < 0.001: measured" "$work/expect_fails.log" ||
  fail "expect_fails: the failure is not printed with its value"
if "$py" - "$work/fails.xml" "$work/fails/estimate.geojson" <<'EOF'; then ok "junit failure carries the measured value"; else fail "junit failure"; fi
import json, re, sys
import xml.etree.ElementTree as ET
suite = ET.parse(sys.argv[1]).getroot().find("testsuite")
assert suite.get("tests") == "2" and suite.get("failures") == "1", suite.attrib
failed = [c for c in suite.findall("testcase") if c.find("failure") is not None]
assert len(failed) == 1 and failed[0].get("name") == "joint_fused.horizontal_error_m < 0.001"
message = failed[0].find("failure").get("message")
measured = float(re.search(r"measured ([-+0-9.eE]+)", message).group(1))
fc = json.load(open(sys.argv[2]))
want = [f["properties"]["horizontal_error_m"] for f in fc["features"]
        if f["properties"].get("method") == "joint_fused"][0]
assert abs(measured - want) <= 1e-6 * want, (measured, want)
EOF

# --- unknown names are bad input before any work ---------------------------------
for x in 'joint_fused.horizontal_err < 6' 'jointfused.horizontal_error_m < 6' 'paper.ok = 1'; do
  rm -rf "$work/bad"
  if run "bad_expect" $BAD_INPUT -- run "$scenario" --mode synthetic --out "$work/bad" \
       --junit "$work/bad.xml" --expect "$x"; then
    [ -e "$work/bad" ] || [ -e "$work/bad.xml" ] && fail "bad_expect '$x': an output was written"
    grep -q "frames" "$work/bad_expect.log" && fail "bad_expect '$x': the flight ran"
    grep -q -- "--expect '$x'" "$work/bad_expect.log" || fail "bad_expect '$x': message"
  fi
done
run unknown_method $BAD_INPUT -- run "$scenario" --mode synthetic --out "$work/bad" \
  --expect 'fused.ok == 1'
grep -q "known methods: usual, terrain, paper, joint, joint_fused" "$work/unknown_method.log" ||
  fail "unknown_method: the known methods are not listed"
run unknown_field $BAD_INPUT -- run "$scenario" --mode synthetic --out "$work/bad" \
  --expect 'paper.nope < 1'
grep -q "known fields: horizontal_error_m, vertical_error_m" "$work/unknown_field.log" ||
  fail "unknown_field: the known fields are not listed"
run not_run $BAD_INPUT -- run "$scenario" --mode synthetic --out "$work/bad" \
  --set 'estimator.methods=[paper]' --expect 'joint.ok == 1'
run junit_in_out $BAD_INPUT -- run "$scenario" --mode synthetic --out "$work/bad" \
  --junit "$work/bad/junit.xml" --expect 'paper.ok == 1'

# --- no covariance: CoT's "unknown" ce and le --------------------------------------
run paper_only 0 -- run "$scenario" --mode synthetic --out "$work/paper" \
  --set 'estimator.methods=[paper]'
if "$py" - "$work/paper/target.cot.xml" <<'EOF'; then ok "cot without a covariance"; else fail "cot unknown ce/le"; fi
import sys
import xml.etree.ElementTree as ET
pt = ET.parse(sys.argv[1]).getroot().find("point")
assert pt.get("ce") == "9999999.0" and pt.get("le") == "9999999.0", pt.attrib
EOF

echo "exports: $failures failure(s)"
[ "$failures" -eq 0 ]
