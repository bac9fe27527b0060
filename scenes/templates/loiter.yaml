# A starting scenario: the paper's loiter (Zhang et al., IEEE TIE 2018,
# Sec. IV; scenes/paper/loiter.yaml) as a rendered world, after
# scenes/tags/loiter_tags.yaml. The side camera circles the GOI clockwise,
# so the GOI stays on the right where the camera looks, and the target is
# shot at the end of the arc.
#   geoloc scenario check THIS_FILE     # can it work? (frames in view, tag sizes, stereo pairs)
#   geoloc run THIS_FILE --out out/run   # fly it: render, detect, estimate
# Every key, its unit, default and range: docs/scenario-format.md; frames
# and signs: docs/conventions.md. Keys left out take their defaults
# (`geoloc scenario check` prints them all).
name: my-loiter
maneuver: loiter                # loiter (side camera, eqs (12)-(16)) | overflight (forward camera)

geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10.0}   # WGS84 of NED (0, 0, 0)

camera:
  mount: side                   # side: looks to starboard, so fly clockwise round the GOI
  depression_deg: 45            # optical axis below the body x-y plane, deg (paper's beta)
  frame_rate_hz: 4              # frames per second; one per GPS sample
  width_px: 640                 # square: from 45 m up at 73 m the GOI is 13.3 deg below the axis
  height_px: 640
  fov_deg: 30                   # full field of view along fov_axis, deg (paper)
  fov_axis: horizontal          # f = 1194 px: a 2 m tag at 86 m spans ~28 px

flight:
  path: arc                     # line | arc
  altitude_m: 45                # above the origin, m (paper's h_a)
  speed_mps: 3.44               # ground speed, m/s (paper's V)
  arc:
    center_north_m: 0           # the orbit's centre, NED m: on the GOI
    center_east_m: 0
    radius_m: 73                # m (paper's R)
    start_angle_deg: 270        # bearing of the UAV from the centre at t = 0: west of it
    sweep_deg: 270              # deg flown (paper's 1.5 pi); lasts radius * sweep / speed = 100 s
    direction: clockwise        # seen from above; clockwise keeps the centre on the right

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
target: {north_m: -26, east_m: 3, down_m: 0,          # the target to locate, NED m
         shot_time_s: 100.0}    # the single shot, the last frame; snaps to the nearest frame

estimator:
  initial_yaw_bias_deg: 0       # eq (16)'s starting delta psi (paper)

world:                          # what is rendered; without it the scenario is synthetic only
  ground: {kind: plane, albedo: 0.5}                  # a uniform grey plane at down 0
  tags:                         # 2 m (scenes/tags has 1.5 m, 21 px at 86 m): over the ~24 px guide
    - {family: tag36h11, id: 0, size_m: 2.0, north_m: 0, east_m: 0, role: goi}
    - {family: tag36h11, id: 1, size_m: 2.0, north_m: -26, east_m: 3, yaw_deg: 10, role: target}

render:
  spp: 4                        # samples per pixel, a square number
  noise: {electrons_at_white: 20000, read_noise_e: 5}   # sensor noise, e-
