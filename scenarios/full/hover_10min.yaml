# The full tier (ctest label `full`): a 10-minute hover at 20 m over grass in calm air, vision
# only. The estimate must not drift: its error over the last minute no larger than over the
# first (issue 5, Done-when 2).
seed: 1
duration_s: 600
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: horizontal_estimate_error_rms_m, max: 0.05}  # measured vs. true position
  - {metric: horizontal_estimate_drift_ratio, max: 1.0}   # last minute's RMS over the first's
  - {metric: hold_horizontal_error_max_m, max: 1.0}
  - {metric: min_features_tracked, min: 4}
  - {metric: diverged, max: 0}
