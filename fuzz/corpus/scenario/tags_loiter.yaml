# The paper's loiter (scenes/paper/loiter.yaml) as a rendered world: the side
# camera circles a GOI tag at R = 73 m, 45 m up; a target tag 26 m from the
# GOI is seen at the end of the arc. The image is square (640 x 640 at the
# paper's 30 deg FOV) because the GOI sits 13.3 deg below the optical axis.
# Frames, units, keys: docs/conventions.md, docs/scenario-format.md,
# docs/renderer.md.
name: loiter-tags
maneuver: loiter

geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10.0}

camera:
  mount: side
  depression_deg: 45            # beta (paper)
  frame_rate_hz: 4              # one frame per GPS sample, as the paper
  width_px: 640                 # square: the GOI is 13.3 deg below the axis
  height_px: 640
  fov_deg: 30                   # paper's FOV: a 1.5 m tag at 86 m spans ~21 px
  fov_axis: horizontal
  distortion: {k1: -0.05, k2: 0.01, p1: 0, p2: 0, k3: 0}   # a mild barrel lens

flight:
  path: arc
  altitude_m: 45                # h_a (paper)
  speed_mps: 3.44               # V (paper)
  arc: {center_north_m: 0, center_east_m: 0, radius_m: 73, start_angle_deg: 270,
        sweep_deg: 270, direction: clockwise}

sensors:
  sigma_px: 1.0                 # synthetic mode only; rendered frames carry their own

goi: {north_m: 0, east_m: 0, down_m: 0}
target: {north_m: -26, east_m: 3, down_m: 0, shot_time_s: 100.0}

world:
  ground:
    kind: plane
    texture: ../../assets/ground_clutter.png   # relative to this file
    texture_size_m: 8
  tags:
    - {family: tag36h11, id: 0, size_m: 1.5, north_m: 0, east_m: 0, down_m: 0, yaw_deg: 0, role: goi}
    - {family: tag36h11, id: 1, size_m: 1.5, north_m: -26, east_m: 3, down_m: 0, yaw_deg: 10, role: target}
    - {family: tag36h11, id: 2, size_m: 1.0, north_m: 10, east_m: -8, yaw_deg: 40}
    - {family: tag25h9, id: 3, size_m: 1.0, north_m: -14, east_m: 12, yaw_deg: -20}

render:
  spp: 4
  seed: 1
  exposure: 1.0
  gamma: 1.0
  sun_azimuth_deg: 135
  sun_elevation_deg: 50
  sun_irradiance: 0.8
  sky_ambient: 0.35
  shadows: true
  noise: {electrons_at_white: 20000, read_noise_e: 5}
  output: grey
