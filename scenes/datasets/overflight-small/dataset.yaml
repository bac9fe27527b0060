# A small example dataset: 12 frames of the bundled overflight, rendered at
# 320 x 240 and exported by geoloc run --export-dataset --export-log wgs84
# (make.sh remakes it). geoloc estimate scenes/datasets/overflight-small --out DIR
# A flight dataset: docs/dataset-format.md. geoloc estimate DIR reads it.
geoloc_dataset: 1
name: "overflight-tags"
geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10}
frames: frames.csv
navigation:
  file: navigation.csv
  max_gap_s: 1
camera:
  calibration: camera_info.yaml
  mount: forward
  depression_deg: 45
shot_time_s: 32
sensors: {sigma_horizontal_m: 0.6, sigma_baro_m: 1.5, sigma_yaw_deg: 5, sigma_pitch_deg: 5, sigma_roll_deg: 5, sigma_px: 1}
estimator:
  linearization: paper_single
  max_wls_iterations: 50
  wls_step_tolerance_deg: 1e-09
  l1: 0
  l2: 0
  rectification: mount_only
  fixed_point_tolerance_deg: 0.001
  fixed_point_max_iterations: 30
  initial_yaw_bias_deg: 0
  terrain_height_error_m: 0
  methods: [usual, terrain, paper, joint, joint_fused]
detector: {quad_decimate: 1, quad_sigma: 0, refine_edges: true, decode_sharpening: 0.25, max_hamming: 0, threads: 1}
tags:
  - {family: "tag36h11", id: 0, size_m: 1.5, role: goi}
  - {family: "tag36h11", id: 1, size_m: 1.5, role: target}
  - {family: "tag36h11", id: 2, size_m: 1, role: clutter}
  - {family: "tag25h9", id: 3, size_m: 1, role: clutter}
truth:                  # for scoring only; the estimators never see it
  goi: {north_m: 0, east_m: 0, down_m: 0}
  target: {north_m: 58, east_m: 5, down_m: 0}
  yaw_bias_deg: 30
  h_m: -45
