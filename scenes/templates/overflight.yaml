# A starting scenario: the paper's overflight (Zhang et al., IEEE TIE 2018,
# Sec. IV; scenes/paper/overflight.yaml) as a rendered world, with the tags
# of scenes/tags/overflight_tags.yaml. The forward camera flies straight
# over the GOI, then takes the single shot of the target ahead.
#   geoloc scenario check THIS_FILE     # can it work? (frames in view, tag sizes, stereo pairs)
#   geoloc run THIS_FILE --out out/run   # fly it: render, detect, estimate
# Every key, its unit, default and range: docs/scenario-format.md; frames
# and signs: docs/conventions.md. Keys left out take their defaults
# (`geoloc scenario check` prints them all).
name: my-overflight
maneuver: overflight            # overflight (forward camera, eqs (10)-(11)) | loiter (side camera)

geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10.0}   # WGS84 of NED (0, 0, 0)

camera:
  mount: forward                # forward: looks ahead along the track; side: to starboard
  depression_deg: 45            # optical axis below the body x-y plane, deg (paper's beta)
  frame_rate_hz: 4              # frames per second; one per GPS sample, as the paper
  width_px: 640                 # image size, px
  height_px: 480
  fov_deg: 30                   # full field of view along fov_axis, deg (paper)
  fov_axis: horizontal          # f = 1194 px: a 1.5 m tag at 64 m spans ~28 px

flight:
  path: line                    # line | arc
  altitude_m: 45                # above the origin, m (paper's h_a)
  speed_mps: 3.44               # ground speed, m/s (paper's V)
  line:                         # the GOI is in view from 78 m to 26 m before it
    start_north_m: -100         # where the line starts, NED m
    start_east_m: 0
    heading_deg: 0              # clockwise from north: due north, over the GOI
    length_m: 115               # lasts length_m / speed_mps = 33.4 s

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
target: {north_m: 58, east_m: 5, down_m: 0,           # the target to locate, NED m
         shot_time_s: 31.98}    # the single shot; snaps to the nearest frame (t = 32 s here)

world:                          # what is rendered; without it the scenario is synthetic only
  ground: {kind: plane, albedo: 0.5}                  # a uniform grey plane at down 0
  tags:                         # AprilTags; size_m is the black border square's edge
    - {family: tag36h11, id: 0, size_m: 1.5, north_m: 0, east_m: 0, role: goi}
    - {family: tag36h11, id: 1, size_m: 1.5, north_m: 58, east_m: 5, yaw_deg: 15, role: target}

render:
  spp: 4                        # samples per pixel, a square number
  noise: {electrons_at_white: 20000, read_noise_e: 5}   # sensor noise, e-
