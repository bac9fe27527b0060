name: &n anchors
maneuver: overflight
goi: &p {north_m: 0, east_m: 0, down_m: 0}
target: *p
extra: *n
