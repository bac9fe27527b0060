# A starting scenario: a gimbal that keeps the GOI tag in the middle of the
# image on a straight pass beside it (scenes/tags/gimbal_tags.yaml as a
# template). Each frame the camera is turned by the gimbal's TRUE pan and
# tilt; the estimators take each bearing's mount from the angles the gimbal
# REPORTS (true + bias + noise, camera.gimbal.report). It is a loiter in the
# paper's sense: eqs (13)-(14) triangulate the GOI in 3-D from the views.
#   geoloc scenario check THIS_FILE     # can it work? (frames in view, tag sizes, stereo pairs)
#   geoloc run THIS_FILE --out out/run   # fly it: render, detect, estimate
# Every key, its unit, default and range: docs/scenario-format.md; pan, tilt
# and the mount: docs/conventions.md ("Gimbal: pan and tilt"). Keys left out
# take their defaults (`geoloc scenario check` prints them all).
name: my-gimbal
maneuver: loiter                # eqs (12)-(14): 3-D triangulation, any camera direction

geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10.0}   # WGS84 of NED (0, 0, 0)

camera:
  mount: gimbal                 # forward | side | fixed | gimbal
  gimbal:
    mode: point_at              # point_at | hold_depression | schedule
    aim: goi                    # point_at: goi | target | point (then point: {north_m, east_m, down_m})
    # mode: hold_depression     # stabilised: depression_deg below the horizon,
    # azimuth_deg: 90           #   azimuth_deg clockwise from the heading
    # depression_deg: 45
    # mode: schedule            # pan/tilt linearly interpolated in time
    # schedule:
    #   - {time_s: 0, pan_deg: 30, tilt_deg: 30}
    #   - {time_s: 20, pan_deg: 150, tilt_deg: 30}
    pan_min_deg: -180           # pan: clockwise from the nose seen from above, deg
    pan_max_deg: 180
    tilt_min_deg: 0             # tilt: below the body x-y plane, deg (90 = straight down)
    tilt_max_deg: 90
    report:                     # what the gimbal reports = true + bias + N(0, sigma^2)
      bias_pan_deg: 0
      bias_tilt_deg: 0
      sigma_pan_deg: 0.1
      sigma_tilt_deg: 0.1
  frame_rate_hz: 4              # frames per second
  width_px: 640                 # image size, px
  height_px: 480
  fov_deg: 40                   # full field of view along fov_axis, deg: a 2.5 m tag at 80 m is ~28 px
  fov_axis: horizontal

flight:
  path: line                    # line | arc | waypoints | orbit
  altitude_m: 45                # m above the NED origin
  speed_mps: 6                  # ground speed, m/s
  line: {start_north_m: -80, start_east_m: -40, heading_deg: 0, length_m: 160}   # 40 m west of the GOI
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
target: {north_m: 8, east_m: 6, down_m: 0,            # the target to locate, NED m
         shot_time_s: 15.0}     # the single shot; snaps to the nearest frame

world:                          # what is rendered; without it the scenario is synthetic only
  ground: {kind: plane, albedo: 0.5}                  # a uniform grey plane at down 0
  tags:                         # AprilTags; size_m is the black border square's edge
    - {family: tag36h11, id: 0, size_m: 2.5, north_m: 0, east_m: 0, role: goi}
    - {family: tag36h11, id: 1, size_m: 2.5, north_m: 8, east_m: 6, yaw_deg: 10, role: target}

render:
  spp: 4                        # samples per pixel, a square number
  noise: {electrons_at_white: 20000, read_noise_e: 5}   # sensor noise, e-
