# Zhang et al., IEEE TIE 2018, Section IV: overflight with the forward camera.
# Values the paper states are marked (paper); the rest are our choices, each
# with the reason. Frames and units: docs/conventions.md.
name: paper-overflight
maneuver: overflight            # overflight | loiter (paper Table I)

geodetic_origin:                # NED origin on the ground plane; any place works
  latitude_deg: 1.2966          # our choice (NUS campus, where the paper flew)
  longitude_deg: 103.7764
  height_m: 10.0

camera:
  mount: forward                # forward camera for overflight (paper Table I)
  depression_deg: 45            # beta (paper)
  frame_rate_hz: 4              # one frame per GPS sample (paper's bearings are at f_GPS)
  width_px: 1024                # our choice: square, so the loiter GOI (13.3 deg off axis) is in view
  height_px: 1024
  fov_deg: 30                   # FOV (paper); spans fov_axis
  fov_axis: horizontal          # our choice; square image, so the vertical FOV is 30 deg too
  distortion: {k1: 0, k2: 0, p1: 0, p2: 0, k3: 0}

flight:
  path: line
  altitude_m: 45                # h_a (paper)
  speed_mps: 3.44               # V (paper)
  line:                         # our choice: the GOI is in view from 78 m to 26 m before it
    start_north_m: -100
    start_east_m: 0
    heading_deg: 0              # due north, straight over the GOI
    length_m: 115

sensors:
  gps_rate_hz: 4                # f_GPS (paper)
  sigma_horizontal_m: 0.6       # DGPS sigma_x = sigma_y (paper)
  sigma_baro_m: 1.5             # sigma_z (paper)
  yaw_bias_deg: 30              # delta psi_a (paper)
  sigma_yaw_deg: 5              # sigma_psi (paper)
  sigma_pitch_deg: 5            # sigma_theta (paper)
  sigma_roll_deg: 5             # sigma_phi (paper)
  sigma_px: 1.0                 # our choice; the paper gives none for its simulation

goi:                            # our choice: on the ground, on the track
  north_m: 0
  east_m: 0
  down_m: 0

target:                         # our choice: 48 m ahead of the shot, 5 m off track, on the ground
  north_m: 58
  east_m: 5
  down_m: 0
  shot_time_s: 31.98            # the UAV is at north 10 m

estimator:
  linearization: paper_single   # eq (9) linearised once at the measured yaw (paper)
  l1: 0                         # 0 = int(N/2) (paper)
  rectification: mount_only     # eq (11) views rectified with the mount alone (docs/reproduction.md)
