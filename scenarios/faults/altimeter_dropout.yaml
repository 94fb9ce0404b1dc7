# The radar altimeter drops out (no valid return) from 20 s to 35 s in hover at 20 m over the
# grass, then sticks (the range it had, repeated to the bit) from 42 s to 55 s while a climb to
# 25 m is commanded at 44 s. Not told, the vision sensor finds it silent after 0.5 s without a
# valid return and stuck after 8 samples alike; meanwhile the height is the features' (their
# image scale), and the helicopter climbs on it though the altimeter still says 20 m.
seed: 1
duration_s: 60
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
faults:
  - {at_s: 20, until_s: 35, altimeter_dropout: true}
  - {at_s: 42, until_s: 55, altimeter_stuck: true}
events:
  - {at_s: 44, altitude_m: 25}
criteria:
  - {metric: fault_detection_time_max_s, max: 1.0}        # each found within 1 s of its start
  - {metric: faults_undetected, max: 0}
  - {metric: fault_false_alarms, max: 0}
  - {metric: height_estimate_error_max_m, max: 0.5}       # measured vs. true height, throughout
  - {metric: height_estimate_error_final_m, max: 0.2}
  - {metric: horizontal_estimate_error_max_m, max: 0.3}
  - {metric: hold_horizontal_error_max_m, max: 0.91}
  - {metric: diverged, max: 0}
