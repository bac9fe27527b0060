# The GOI 200 m east of a northbound line: the forward camera never sees it.
name: goi-off-track
maneuver: overflight
camera: {mount: forward, depression_deg: 45, width_px: 640, height_px: 480, fov_deg: 30}
flight:
  path: line
  altitude_m: 45
  line: {start_north_m: -100, length_m: 115}
goi: {north_m: 0, east_m: 200}
target: {north_m: 58, east_m: 5, shot_time_s: 31.98}
