# An orbit about a GOI tag in a wind: one turn, radius 60 m, 40 m up, at
# 6 m/s ground speed, clockwise with the starboard camera looking in; the
# centre given as latitude/longitude (here the NED origin itself). A 2 m/s
# wind towards the east crabs the nose off the track by asin(w_cross /
# v_air), up to 19 deg; the coordinated bank is atan(v^2 / (g r)) = 3.5 deg;
# the attitude shakes by 0.2 deg rms.
#   geoloc run scenes/tags/orbit_tags.yaml --out out/orbit
#   geoloc run scenes/tags/orbit_tags.yaml --mode synthetic --out out/orbit-synthetic
# Frames, units, keys: docs/conventions.md, docs/scenario-format.md,
# docs/renderer.md.
name: orbit-tags
maneuver: loiter

geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10.0}

camera:
  mount: side
  depression_deg: 34            # the GOI is 33.7 deg below the horizon
  frame_rate_hz: 4
  width_px: 960
  height_px: 720
  fov_deg: 70                   # wide enough for the crab angle; a 2.5 m tag at 72 m spans ~24 px
  fov_axis: horizontal
  distortion: {k1: -0.05, k2: 0.01, p1: 0, p2: 0, k3: 0}   # a mild barrel lens

flight:
  path: orbit
  altitude_m: 40
  speed_mps: 6                  # ground speed
  bank_limit_deg: 30            # the 60 m radius needs 3.5 deg
  bank: true
  orbit:
    center_latitude_deg: 1.2966
    center_longitude_deg: 103.7764
    radius_m: 60
    start_angle_deg: 270        # west of the centre, heading north
    direction: clockwise
    turns: 1
  wind: {north_mps: 0, east_mps: 2}   # towards the east
  jitter: {sigma_deg: 0.2, bandwidth_hz: 2, seed: 1}

sensors:
  sigma_px: 1.0                 # synthetic mode only; rendered frames carry their own

goi: {north_m: 0, east_m: 0, down_m: 0}
target: {north_m: -22, east_m: 10, down_m: 0, shot_time_s: 40.0}

world:
  ground:
    kind: plane
    texture: ../../assets/ground_clutter.png   # relative to this file
    texture_size_m: 8
  tags:
    - {family: tag36h11, id: 0, size_m: 2.5, north_m: 0, east_m: 0, down_m: 0, yaw_deg: 0, role: goi}
    - {family: tag36h11, id: 1, size_m: 2.5, north_m: -22, east_m: 10, down_m: 0, yaw_deg: 10, role: target}
    - {family: tag36h11, id: 2, size_m: 1.5, north_m: 10, east_m: -8, yaw_deg: 40}

render:
  spp: 4
  seed: 1
  sun_azimuth_deg: 135
  sun_elevation_deg: 50
  noise: {electrons_at_white: 20000, read_noise_e: 5}
