# Issue 16: 0.4 m tags are in view but far too small to detect (about 9 px
# at their closest, below the ~24 px of tag36h11). They were reported as
# "the GOI is in view in 0 frames"; now check and run both say the GOI is
# in view in N frames, detected in 0, and how large the tag must be. A
# short flight at 320 x 240 keeps the rendered run quick.
name: small-tags
maneuver: overflight
camera: {mount: forward, depression_deg: 45, width_px: 320, height_px: 240, fov_deg: 30}
flight:
  path: line
  altitude_m: 45
  line: {start_north_m: -70, length_m: 60}
goi: {}
target: {north_m: 30, east_m: 2, shot_time_s: 10}
world:
  ground: {kind: plane, albedo: 0.5}
  tags:
    - {family: tag36h11, id: 0, size_m: 0.4, role: goi}
    - {family: tag36h11, id: 1, size_m: 0.4, north_m: 30, east_m: 2, role: target}
render: {spp: 1}
