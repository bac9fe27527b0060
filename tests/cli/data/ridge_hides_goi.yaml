# A ridge across the track hides the GOI from the far end of its view: the
# camera (45 m up, flying north) looks over the ridge's 15 m peak at north
# -20 to the GOI at the origin, which the sight line clears only from north
# -60 on (15 m > 45 x 20 / -n for n < -60). `scenario check` counts the
# frames south of that as hidden by terrain and warns; with height_scale_m
# 0.0022 (a 33 m ridge) the GOI is hidden in every frame, which check and run
# both report. ridge.png: 81 x 241 samples, 1 m apart, up(north) =
# max(0, 15 (1 - |north + 20| / 10)) m at 1 mm per count, every kink on a
# row (the drawn triangles hold it exactly). 320 x 240 at 2 Hz keeps the
# rendered run quick.
name: ridge-hides-goi
maneuver: overflight
camera: {mount: forward, depression_deg: 45, frame_rate_hz: 2, width_px: 320, height_px: 240,
         fov_deg: 30}
flight:
  path: line
  altitude_m: 45
  speed_mps: 4
  line: {start_north_m: -100, length_m: 115}
sensors: {gps_rate_hz: 2}
goi: {}
target: {north_m: 58, east_m: 5, shot_time_s: 28}
world:
  ground: {kind: heightmap, file: ridge.png, resolution_m: 1, height_scale_m: 0.001, albedo: 0.5}
  tags:
    - {family: tag36h11, id: 0, size_m: 1.5, role: goi}
    - {family: tag36h11, id: 1, size_m: 1.5, north_m: 58, east_m: 5, role: target}
render: {spp: 1}
