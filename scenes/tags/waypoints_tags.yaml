# A waypoint flight about a GOI tag: three sides of a square 146 m across,
# flown clockwise with the starboard camera looking in at the GOI, the turns
# flown as fillets at the 20 deg bank limit (r = v^2 / (g tan 20 deg) = 18 m)
# with the coordinated bank in the attitude, and a 5 m climb on the second
# side. maneuver: loiter, whose eqs (13)-(14) triangulate in 3-D and so take
# the climb (eq (11) of the overflight needs a level flight).
#   geoloc run scenes/tags/waypoints_tags.yaml --out out/waypoints
#   geoloc run scenes/tags/waypoints_tags.yaml --mode synthetic --out out/waypoints-synthetic
# Frames, units, keys: docs/conventions.md, docs/scenario-format.md,
# docs/renderer.md.
name: waypoints-tags
maneuver: loiter

geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10.0}

camera:
  mount: side
  depression_deg: 30            # the GOI is 25-32 deg below the horizon from the sides
  frame_rate_hz: 4
  width_px: 960
  height_px: 720
  fov_deg: 50                   # a 3 m tag at 96 m spans ~32 px
  fov_axis: horizontal
  distortion: {k1: -0.05, k2: 0.01, p1: 0, p2: 0, k3: 0}   # a mild barrel lens

flight:
  path: waypoints
  altitude_m: 45                # the default of every waypoint
  speed_mps: 8                  # the default of every leg
  bank_limit_deg: 20            # fillet radius 17.9 m at 8 m/s
  bank: true                    # roll 20 deg in the turns
  waypoints:
    max_climb_rate_mps: 1.0
    max_flight_path_angle_deg: 5
    points:
      - {north_m: -40, east_m: -73}                  # on the west side, heading north
      - {north_m: 73, east_m: -73}                   # north-west corner
      - {north_m: 73, east_m: 73, altitude_m: 50}    # north-east corner: 5 m up along the north side
      - {north_m: -73, east_m: 73, altitude_m: 50}   # south-east corner
      - {north_m: -73, east_m: 20, altitude_m: 50}   # along the south side

sensors:
  sigma_px: 1.0                 # synthetic mode only; rendered frames carry their own

goi: {north_m: 0, east_m: 0, down_m: 0}
target: {north_m: -20, east_m: 15, down_m: 0, shot_time_s: 42.0}

world:
  ground:
    kind: plane
    texture: ../../assets/ground_clutter.png   # relative to this file
    texture_size_m: 8
  tags:
    - {family: tag36h11, id: 0, size_m: 3.0, north_m: 0, east_m: 0, down_m: 0, yaw_deg: 0, role: goi}
    - {family: tag36h11, id: 1, size_m: 3.0, north_m: -20, east_m: 15, down_m: 0, yaw_deg: 10, role: target}
    - {family: tag36h11, id: 2, size_m: 1.5, north_m: 12, east_m: -10, yaw_deg: 40}

render:
  spp: 4
  seed: 1
  sun_azimuth_deg: 135
  sun_elevation_deg: 50
  noise: {electrons_at_white: 20000, read_noise_e: 5}
