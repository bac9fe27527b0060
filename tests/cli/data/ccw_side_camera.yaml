# Issue 16: a side camera on a counter-clockwise arc looks away from the
# circle; the GOI at its centre is never in view. `geoloc scenario check`
# must say to fly clockwise, and `geoloc run` fail in the same words.
name: ccw-side-camera
maneuver: loiter
camera: {mount: side, depression_deg: 45, width_px: 640, height_px: 640, fov_deg: 30}
flight:
  path: arc
  altitude_m: 45
  arc: {radius_m: 73, start_angle_deg: 270, sweep_deg: 90, direction: counterclockwise}
goi: {}
target: {north_m: 10, east_m: -10, shot_time_s: 20}
