#!/usr/bin/env bash
# Remakes this example dataset (docs/dataset-format.md) from the bundled
# overflight scenario: the flight rendered small (320 x 240, one sample per
# pixel, no sensor noise, so that the PNGs stay small), exported with a WGS84
# log in degrees as a GPS/AHRS would write it, then cut to 12 frames: nine
# that show the GOI and three about the single shot that show the target;
# the manifest leaves the maneuver, the log's rate and the ground speed to
# be taken from the track.
#   bash scenes/datasets/overflight-small/make.sh GEOLOC_BINARY
set -eu
geoloc="$1"
here="$(cd "$(dirname "$0")" && pwd)"
src="$here/../../.."
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
"$geoloc" run "$src/scenes/tags/overflight_tags.yaml" --out "$tmp/run" \
  --set camera.width_px=320 --set camera.height_px=240 --set render.spp=1 \
  --set render.noise.electrons_at_white=0 --set render.noise.read_noise_e=0 \
  --export-dataset "$tmp/ds" --export-log wgs84
keep="51 59 64 67 70 73 76 78 80 126 128 130"
python3 - "$tmp/ds" "$keep" <<'PY'
import sys
ds, keep = sys.argv[1], {int(k) for k in sys.argv[2].split()}
lines = open(ds + '/frames.csv').read().splitlines(keepends=True)
out = [l for l in lines if l.startswith('#') or l.startswith('file,')]
out += [l for l in lines if l.startswith('frames/') and int(l[13:19]) in keep]
open(ds + '/frames.csv', 'w').writelines(out)
PY
rm -rf "$here/frames"
mkdir -p "$here/frames"
for k in $keep; do cp "$tmp/ds/frames/frame_$(printf %06d "$k").png" "$here/frames/"; done
cp "$tmp/ds/frames.csv" "$tmp/ds/navigation.csv" "$tmp/ds/camera_info.yaml" "$here/"
# Without the maneuver, the log's rate and the ground speed, which the
# reader then takes from the track, as it would for a recorded flight.
sed -e '1,2d' -e '/^maneuver:/d' -e '/^  rate_hz:/d' -e '/^  speed_mps:/d' \
  "$tmp/ds/dataset.yaml" >"$here/dataset.yaml.body"
{
  echo "# A small example dataset: 12 frames of the bundled overflight, rendered at"
  echo "# 320 x 240 and exported by geoloc run --export-dataset --export-log wgs84"
  echo "# (make.sh remakes it). geoloc estimate scenes/datasets/overflight-small --out DIR"
  cat "$here/dataset.yaml.body"
} >"$here/dataset.yaml"
rm "$here/dataset.yaml.body"
