# The hover envelope's high corner: 120 m over the grass, the camera's far limit for the hold
# (scenes/camera.yaml far_limit_m; a scenario asking for more is refused). Calm air: the
# estimate's protection level is ~1.7 m there, past the desired box the integrity monitor alerts
# on (its status unusable: above_alert_limit) but within the hold's alert limit (ADS-33E's
# adequate box, control/control.yaml hold_alert_limit_m), so the hold flies on it; the true
# error is a tenth of that.
seed: 3
duration_s: 40
scene: ../../scenes/grass.yaml
initial: {altitude_m: 120, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
criteria:
  - {metric: hold_horizontal_error_max_m, max: 0.91}   # ADS-33E hover, desired
  - {metric: hold_height_error_max_m, max: 0.61}
  - {metric: horizontal_estimate_error_max_m, max: 0.5}
  - {metric: attitude_hold_s, max: 0}                 # held on the estimate throughout, never given up
  - {metric: diverged, max: 0}
