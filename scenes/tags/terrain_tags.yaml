# The overflight of scenes/tags/overflight_tags.yaml over a heightmap terrain
# (issue 16): a gentle rise to the north and a hill under the target, so that
# the target's tag stands 3.24 m above the GOI's. The paper method assumes
# both share one ground plane (eqs (17)-(18)); report.md states the height
# difference and the error that assumption predicts. The heightmap is
# assets/terrain_hill.png (16-bit, 1 mm per count, written by
# assets/make_terrain_heightmap.py, which also prints the tags' down_m below).
# Render with
#   geoloc render scenes/tags/terrain_tags.yaml --frames 0:8 --out out/terrain
# Frames, units, keys: docs/conventions.md, docs/scenario-format.md,
# docs/renderer.md.
name: terrain-tags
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
target: {north_m: 58, east_m: 5, down_m: -3.24, shot_time_s: 31.98}

world:
  ground:
    kind: heightmap
    file: ../../assets/terrain_hill.png        # relative to this file
    resolution_m: 1                            # 121 x 181 samples, 1 m apart
    height_scale_m: 0.001                      # 1 mm per count, brighter is higher
    down_m: 10                                 # count 0 lies 10 m below the origin
    north_m: 5                                 # the map's centre
    east_m: 0
    texture: ../../assets/ground_clutter.png
    texture_size_m: 8
  tags:                                        # each on the terrain (a level pad under it)
    - {family: tag36h11, id: 0, size_m: 1.5, north_m: 0, east_m: 0, down_m: 0, yaw_deg: 0, role: goi}
    - {family: tag36h11, id: 1, size_m: 1.5, north_m: 58, east_m: 5, down_m: -3.24, yaw_deg: 15, role: target}
    - {family: tag36h11, id: 2, size_m: 1.0, north_m: -12, east_m: 6, down_m: 0.36, yaw_deg: 40}
    - {family: tag25h9, id: 3, size_m: 1.0, north_m: 20, east_m: -7, down_m: -0.628, yaw_deg: -20}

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
