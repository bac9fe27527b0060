%YAML 1.2
---
name: !!str 12
camera: {width_px: !!int "640", fov_deg: .inf, depression_deg: .nan}
...
---
name: second
