# Several and moving targets over the rendered world of
# scenes/tags/overflight_tags.yaml: a moving primary (a truck whose tag rides
# its track), a static secondary (a shed) and a moving decoy (a van, detected
# and reported, never geolocated), each marked by its own tag (tag_id), with
# the GOI's tag, two clutter tags and the crate. The renderers draw every
# moving tag where it is at each frame's time (docs/renderer.md, "Moving
# tags"). Run with
#   geoloc run scenes/tags/targets_tags.yaml --mode rendered --out out/targets
# Frames, units, keys: docs/conventions.md, docs/scenario-format.md,
# docs/renderer.md.
name: targets-tags
maneuver: overflight

geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10.0}

camera:
  mount: forward
  depression_deg: 45            # beta (paper)
  frame_rate_hz: 4
  width_px: 640                 # small, for speed
  height_px: 480
  fov_deg: 30                   # paper's FOV: a 1.5 m tag at 64 m spans ~28 px
  fov_axis: horizontal
  distortion: {k1: -0.05, k2: 0.01, p1: 0, p2: 0, k3: 0}   # a mild barrel lens

flight:
  path: line
  altitude_m: 45                # h_a (paper)
  speed_mps: 3.44               # V (paper)
  line: {start_north_m: -100, start_east_m: 0, heading_deg: 0, length_m: 115}

sensors:
  sigma_px: 1.0

goi: {north_m: 0, east_m: 0, down_m: 0}
target:
  name: truck
  tag_id: 1
  track: {speed_mps: 0.4, points: [{north_m: 52, east_m: 6}, {north_m: 60, east_m: -4}]}
  shot_time_s: 31.98
targets:
  - {name: shed, tag_id: 2, north_m: 40, east_m: -6, shot_time_s: 25}
  - name: van
    role: decoy
    tag_id: 4
    track: {speed_mps: 1, start_time_s: 5, points: [{north_m: 30, east_m: 8}, {north_m: 30, east_m: -8}]}

world:
  ground:
    kind: plane
    texture: ../../assets/ground_clutter.png   # relative to this file
    texture_size_m: 8                          # one 512 px tile covers 8 m
  tags:
    - {family: tag36h11, id: 0, size_m: 1.5, north_m: 0, east_m: 0, down_m: 0, yaw_deg: 0, role: goi}
    # The targets' tags, each at its target (a track's first point).
    - {family: tag36h11, id: 1, size_m: 1.5, north_m: 52, east_m: 6, down_m: 0, yaw_deg: 15, role: target}
    - {family: tag36h11, id: 2, size_m: 1.5, north_m: 40, east_m: -6, down_m: 0, yaw_deg: -10, role: target}
    - {family: tag36h11, id: 4, size_m: 1.5, north_m: 30, east_m: 8, down_m: 0, yaw_deg: 30, role: target}
    # Clutter: ids no target tag of the same family has.
    - {family: tag36h11, id: 5, size_m: 1.0, north_m: -12, east_m: 6, yaw_deg: 40}
    - {family: tag25h9, id: 3, size_m: 1.0, north_m: 20, east_m: -7, yaw_deg: -20}
  models:
    - {gltf: ../../assets/crate.gltf, north_m: 6, east_m: -4, yaw_deg: 30}

render:
  spp: 4
  seed: 1
  exposure: 1.2                 # white print (0.8) in full sun stays below full scale
  gamma: 1.0                    # linear, as machine-vision cameras ship
  sun_azimuth_deg: 135
  sun_elevation_deg: 50
  sun_irradiance: 0.8
  sky_ambient: 0.35
  shadows: true
  noise: {electrons_at_white: 20000, read_noise_e: 5}
  exposure_time_s: 0.004
  motion_blur: false
  output: grey
  depth_exr: true
  id_mask: true
