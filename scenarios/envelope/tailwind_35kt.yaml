# The hover envelope's windy corner, from behind: 20 m above the grass, heading north, in a steady
# 35 kt wind from the south (from behind) with Dryden turbulence for 35 kt at 20 ft
# (MIL-F-8785C's low-altitude model). The true position must stay within the ADS-33E hover
# "desired" box.
seed: 12
duration_s: 40
scene: ../../scenes/grass.yaml
plant:
  environment:
    wind_ned: [18.006, 0.0, 0.0]    # 35 kt from the south
    turbulence: {w20_kt: 35}
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: hold_horizontal_error_max_m, max: 0.91}   # ADS-33E hover, desired
  - {metric: hold_height_error_max_m, max: 0.61}
  - {metric: hold_heading_error_max_deg, max: 5.0}
  - {metric: horizontal_estimate_error_max_m, max: 0.3}
  - {metric: attitude_hold_s, max: 0}                 # held on the estimate throughout, never given up
  - {metric: diverged, max: 0}
