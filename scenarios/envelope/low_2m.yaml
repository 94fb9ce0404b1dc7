# The hover envelope's low corner: the helicopter's reference point 2 m over the grass (the skids
# 0.55 m up, in the rotor's ground effect), calm air, vision-only position hold. The camera is
# 1 m over the ground: it sees 1.1 x 0.8 m of it, the grass's stones and tufts magnified ~14
# times, and tracks 1 to 5 features (the estimate's protection level rises when it has 1 or 2).
seed: 2
duration_s: 30
scene: ../../scenes/grass.yaml
initial: {altitude_m: 2, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: hold_horizontal_error_max_m, max: 0.91}   # ADS-33E hover, desired
  - {metric: hold_height_error_max_m, max: 0.61}
  - {metric: horizontal_estimate_error_max_m, max: 0.05}
  - {metric: min_features_tracked, min: 1}
  - {metric: attitude_hold_s, max: 0}                 # held on the estimate throughout, never given up
  - {metric: diverged, max: 0}
