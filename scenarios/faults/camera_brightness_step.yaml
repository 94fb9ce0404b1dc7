# The video gain halves in hover at 20 m over the grass (an iris or AGC fault) from 20 s, and
# comes back at 35 s. The normalized cross-correlation does not care; the monitor sees the
# features' brightness against their templates' stepped (the median ratio beyond x1.3 two cycles
# in a row), reports it, and the templates are captured anew in the new light.
seed: 1
duration_s: 50
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
faults:
  - {at_s: 20, until_s: 35, camera_brightness_step: 0.5}
criteria:
  - {metric: fault_detection_time_max_s, max: 0.2}
  - {metric: faults_undetected, max: 0}
  - {metric: fault_false_alarms, max: 0}
  - {metric: horizontal_estimate_error_max_m, max: 0.3}   # measured vs. true, throughout
  - {metric: hold_horizontal_error_max_m, max: 0.91}      # true position: ADS-33E desired
  - {metric: hold_height_error_max_m, max: 0.61}
  - {metric: diverged, max: 0}
