# 60 s hover at 20 m above a grass field in calm air, vision-only position hold.
seed: 1
duration_s: 60
scene: ../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: horizontal_estimate_error_rms_m, max: 0.3}   # measured vs. true position
  - {metric: hold_horizontal_error_max_m, max: 1.0}       # true position within 1 m after 5 s
  - {metric: min_features_tracked, min: 4}                # at least 4 features at all times
  - {metric: diverged, max: 0}
