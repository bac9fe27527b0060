# Study: how the target error grows with the pixel noise at flight-test noise
# (sigma_xy 0.2 m, sigma_z 1 m, attitude 1 deg), where the attitude noise
# hides the pixel noise less than at the paper's. The paper's loiter
# (scenes/paper/loiter.yaml) with those sensors:
#   geoloc sweep scenes/studies/pixel_noise_flight_test.yaml \
#     --vary sensors.sigma_px=0,0.5,1,2,4,8 --runs 200 --out out/pixel_noise_flight_test
# At sigma_px = 0 there is no Cramer-Rao bound (it needs every sigma > 0).
name: study-pixel-noise-flight-test
maneuver: loiter                # overflight | loiter (paper Table I)

geodetic_origin:
  latitude_deg: 1.2966          # our choice (NUS campus, where the paper flew)
  longitude_deg: 103.7764
  height_m: 10.0

camera:
  mount: side                   # side (starboard) camera for loitering (paper Table I)
  depression_deg: 45            # beta (paper)
  frame_rate_hz: 4              # one frame per GPS sample
  width_px: 1024                # our choice: square; from 45 m at R = 73 m the GOI is 13.3 deg
  height_px: 1024               #   below the axis, inside the +-15 deg of a square 30 deg view
  fov_deg: 30                   # FOV (paper)
  fov_axis: horizontal
  distortion: {k1: 0, k2: 0, p1: 0, p2: 0, k3: 0}

flight:
  path: arc
  altitude_m: 45                # h_a (paper)
  speed_mps: 3.44               # V (paper)
  arc:
    center_north_m: 0           # our choice: orbit centred on the GOI
    center_east_m: 0
    radius_m: 73                # R (paper)
    start_angle_deg: 270        # our choice: start west of the GOI
    sweep_deg: 270              # alpha = 1.5 pi (paper)
    direction: clockwise        # GOI on the right, where the side camera looks

sensors:
  gps_rate_hz: 4                # f_GPS (paper)
  sigma_horizontal_m: 0.2       # flight test
  sigma_baro_m: 1.0             # flight test
  yaw_bias_deg: 30              # delta psi_a (paper)
  sigma_yaw_deg: 1              # flight test
  sigma_pitch_deg: 1            # flight test
  sigma_roll_deg: 1             # flight test
  sigma_px: 1.0                 # our choice; the paper gives none for its simulation

goi:                            # our choice: the orbit centre, on the ground
  north_m: 0
  east_m: 0
  down_m: 0

target:                         # our choice: 47 m north of the UAV at the end of the arc
  north_m: -26
  east_m: 3
  down_m: 0
  shot_time_s: 100.0            # the last frame; the UAV is due south of the GOI

estimator:
  linearization: paper_single   # eq (9) linearised once at the measured yaw (paper)
  l2: 0                         # 0 = int(N/2); the paper does not give l2
  fixed_point_tolerance_deg: 0.001   # eq (16) stop
  fixed_point_max_iterations: 30
  initial_yaw_bias_deg: 0       # delta psi_0 (paper)
