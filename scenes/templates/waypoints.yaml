# A starting scenario: a waypoint flight about a GOI tag (scenes/tags/
# waypoints_tags.yaml as a template): three sides of a square 146 m across,
# flown clockwise with the starboard camera looking in at the GOI, the turns
# flown as fillet arcs at the bank limit, and a 5 m climb on the second side.
# It is a loiter in the paper's sense: eqs (13)-(14) triangulate in 3-D from
# each frame's measured position, so they take the climb (the overflight's
# eq (11) needs a level flight and is refused one that climbs).
#   geoloc scenario check THIS_FILE     # can it work? (frames in view, tag sizes, stereo pairs)
#   geoloc run THIS_FILE --out out/run   # fly it: render, detect, estimate
# Every key, its unit, default and range: docs/scenario-format.md; frames
# and signs: docs/conventions.md. Keys left out take their defaults
# (`geoloc scenario check` prints them all).
name: my-waypoints
maneuver: loiter                # side camera, eqs (12)-(14)

geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10.0}   # WGS84 of NED (0, 0, 0)

camera:
  mount: side                   # looks to starboard: keep the GOI on the right (fly clockwise)
  depression_deg: 30            # optical axis below the body x-y plane, deg
  frame_rate_hz: 4              # frames per second
  width_px: 960                 # image size, px
  height_px: 720
  fov_deg: 50                   # full field of view along fov_axis, deg: a 3 m tag at 96 m is ~32 px
  fov_axis: horizontal

flight:
  path: waypoints               # line | arc | waypoints | orbit
  altitude_m: 45                # every waypoint's altitude unless it gives its own, m
  speed_mps: 8                  # every leg's ground speed unless its first point gives one, m/s
  bank_limit_deg: 20            # turns are fillets of radius v^2 / (g tan 20 deg) = 18 m
  bank: true                    # roll into the turns (coordinated); false keeps the wings level
  waypoints:
    max_climb_rate_mps: 1.0     # a leg may not climb or descend faster, m/s
    max_flight_path_angle_deg: 5
    points:                     # NED metres from the origin (or latitude_deg/longitude_deg)
      - {north_m: -40, east_m: -73}                  # west side, heading north
      - {north_m: 73, east_m: -73}                   # north-west corner
      - {north_m: 73, east_m: 73, altitude_m: 50}    # north-east corner: 5 m up along the north side
      - {north_m: -73, east_m: 73, altitude_m: 50}   # south-east corner
      - {north_m: -73, east_m: 20, altitude_m: 50}   # along the south side
  # wind: {north_mps: 0, east_mps: 2}                # the air's velocity: the nose crabs into it
  # jitter: {sigma_deg: 0.2, bandwidth_hz: 2}        # a small seeded wobble of the true attitude

sensors:                        # the simulated GPS, baro and AHRS (paper's values)
  gps_rate_hz: 4
  sigma_horizontal_m: 0.6
  sigma_baro_m: 1.5
  yaw_bias_deg: 30              # the AHRS yaw bias the method estimates
  sigma_yaw_deg: 5
  sigma_pitch_deg: 5
  sigma_roll_deg: 5
  sigma_px: 1.0                 # rendered mode: the pixel noise the estimator assumes, not noise
                                # that is added (the rendered frames carry their own)

goi: {north_m: 0, east_m: 0, down_m: 0}               # ground object of interest, NED m
target: {north_m: -20, east_m: 15, down_m: 0,         # the target to locate, NED m
         shot_time_s: 42.0}     # the single shot; snaps to the nearest frame

world:                          # what is rendered; without it the scenario is synthetic only
  ground: {kind: plane, albedo: 0.5}                  # a uniform grey plane at down 0
  tags:                         # AprilTags; size_m is the black border square's edge
    - {family: tag36h11, id: 0, size_m: 3.0, north_m: 0, east_m: 0, role: goi}
    - {family: tag36h11, id: 1, size_m: 3.0, north_m: -20, east_m: 15, yaw_deg: 10, role: target}

render:
  spp: 4                        # samples per pixel, a square number
  noise: {electrons_at_white: 20000, read_noise_e: 5}   # sensor noise, e-
