# A gimbal that keeps a GOI tag in the middle of the image: a straight pass
# 40 m west of the GOI, 45 m up at 6 m/s, the gimbal pointing at the GOI in
# every frame (pan from about 27 deg to 153 deg, tilt 27 to 48 deg). The
# gimbal reports its angles with 0.1 deg of white noise, and the estimators
# take each bearing's mount from the reported angles (docs/conventions.md,
# "Gimbal: pan and tilt"). maneuver: loiter, whose eqs (13)-(14)
# triangulate the GOI in 3-D from views along the pass.
#   geoloc run scenes/tags/gimbal_tags.yaml --out out/gimbal
#   geoloc run scenes/tags/gimbal_tags.yaml --mode synthetic --out out/gimbal-synthetic
# Frames, units, keys: docs/conventions.md, docs/scenario-format.md,
# docs/renderer.md.
name: gimbal-tags
maneuver: loiter

geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10.0}

camera:
  mount: gimbal
  gimbal:
    mode: point_at
    aim: goi                    # the optical axis through the GOI
    pan_min_deg: -180
    pan_max_deg: 180
    tilt_min_deg: 0
    tilt_max_deg: 90
    report: {bias_pan_deg: 0, bias_tilt_deg: 0, sigma_pan_deg: 0.1, sigma_tilt_deg: 0.1}
  frame_rate_hz: 4
  width_px: 640
  height_px: 480
  fov_deg: 40                   # a 2.5 m tag at 60-100 m spans 22-37 px
  fov_axis: horizontal
  distortion: {k1: -0.05, k2: 0.01, p1: 0, p2: 0, k3: 0}   # a mild barrel lens

flight:
  path: line
  altitude_m: 45
  speed_mps: 6
  line: {start_north_m: -80, start_east_m: -40, heading_deg: 0, length_m: 160}
  jitter: {sigma_deg: 0.2, bandwidth_hz: 2, seed: 1}   # the gimbal points through it

sensors:
  sigma_px: 1.0                 # synthetic mode only; rendered frames carry their own

goi: {north_m: 0, east_m: 0, down_m: 0}
target: {north_m: 8, east_m: 6, down_m: 0, shot_time_s: 15.0}

world:
  ground:
    kind: plane
    texture: ../../assets/ground_clutter.png   # relative to this file
    texture_size_m: 8
  tags:
    - {family: tag36h11, id: 0, size_m: 2.5, north_m: 0, east_m: 0, down_m: 0, yaw_deg: 0, role: goi}
    - {family: tag36h11, id: 1, size_m: 2.5, north_m: 8, east_m: 6, down_m: 0, yaw_deg: 10, role: target}
    - {family: tag36h11, id: 2, size_m: 2.0, north_m: -6, east_m: 5, yaw_deg: 40}

render:
  spp: 4
  seed: 1
  sun_azimuth_deg: 135
  sun_elevation_deg: 50
  noise: {electrons_at_white: 20000, read_noise_e: 5}
