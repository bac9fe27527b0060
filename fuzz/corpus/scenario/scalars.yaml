name: "\u00e9\x00"
flight:
  altitude_m: 1e308
  speed_mps: -0
  line: {length_m: 0x10, heading_deg: 0o17}
sensors: {sigma_px: ~}
