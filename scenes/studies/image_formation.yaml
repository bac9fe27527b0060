# Study (rendered): image formation. The rendered overflight
# (scenes/tags/overflight_tags.yaml) with motion blur on; three sweeps of the
# sensor and the renderer (scenes/studies/README.md):
#   sensor noise:   --vary render.noise.electrons_at_white=1000,3000,10000,30000,100000
#   exposure/blur:  --vary render.exposure_time_s=0.002,0.008,0.032,0.064
#   samples/pixel:  --vary render.spp=1,4,9,16 --set render.motion_blur=false
# e.g.
#   geoloc sweep scenes/studies/image_formation.yaml --mode rendered \
#     --vary render.noise.electrons_at_white=1000,3000,10000,30000,100000 \
#     --runs 20 --out out/sensor_noise
name: study-image-formation
maneuver: overflight

geodetic_origin: {latitude_deg: 1.2966, longitude_deg: 103.7764, height_m: 10.0}

camera:
  mount: forward
  depression_deg: 45            # beta (paper)
  frame_rate_hz: 4
  width_px: 640                 # small, for speed
  height_px: 480
  fov_deg: 30                   # paper's FOV: a 1.5 m tag at 64 m spans ~28 px
  fov_axis: horizontal
  distortion: {k1: -0.05, k2: 0.01, p1: 0, p2: 0, k3: 0}   # a mild barrel lens

flight:
  path: line
  altitude_m: 45                # h_a (paper)
  speed_mps: 3.44               # V (paper)
  line: {start_north_m: -100, start_east_m: 0, heading_deg: 0, length_m: 115}

sensors:
  sigma_px: 1.0

goi: {north_m: 0, east_m: 0, down_m: 0}
target: {north_m: 58, east_m: 5, down_m: 0, shot_time_s: 31.98}

world:
  ground:
    kind: plane
    texture: ../../assets/ground_clutter.png   # relative to this file
    texture_size_m: 8                          # one 512 px tile covers 8 m
  tags:
    - {family: tag36h11, id: 0, size_m: 1.5, north_m: 0, east_m: 0, down_m: 0, yaw_deg: 0, role: goi}
    - {family: tag36h11, id: 1, size_m: 1.5, north_m: 58, east_m: 5, down_m: 0, yaw_deg: 15, role: target}
    - {family: tag36h11, id: 2, size_m: 1.0, north_m: -12, east_m: 6, yaw_deg: 40}
    - {family: tag25h9, id: 3, size_m: 1.0, north_m: 20, east_m: -7, yaw_deg: -20}
  models:
    - {gltf: ../../assets/crate.gltf, north_m: 6, east_m: -4, yaw_deg: 30}

render:
  spp: 4
  seed: 1
  exposure: 1.2                 # white print (0.8) in full sun stays below full scale
  gamma: 1.0                    # linear, as machine-vision cameras ship
  sun_azimuth_deg: 135
  sun_elevation_deg: 50
  sun_irradiance: 0.8
  sky_ambient: 0.35
  shadows: true
  noise: {electrons_at_white: 20000, read_noise_e: 5}
  exposure_time_s: 0.004
  motion_blur: true             # the samples spread over exposure_time_s (needs spp > 1)
  output: grey
  depth_exr: false             # outputs of geoloc render only
  id_mask: false
