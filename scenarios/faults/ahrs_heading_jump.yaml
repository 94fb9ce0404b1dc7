# The AHRS heading jumps by 30 deg at 20 s (until 40 s), then freezes (holds the value it had)
# from 45 s to 55 s while a 45 deg turn is commanded at 47 s, in hover at 20 m over the grass.
# Not told, the vision sensor finds the jump by its heading gate (outside it 5 cycles in a row)
# and the freeze by its heading repeating to the bit; while either lasts the heading is the
# features' alone, and the turn is flown on it.
seed: 1
duration_s: 60
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
faults:
  - {at_s: 20, until_s: 40, ahrs_heading_jump_deg: 30}
  - {at_s: 45, until_s: 55, ahrs_heading_freeze: true}
events:
  - {at_s: 47, heading_deg: 45}
criteria:
  - {metric: fault_detection_time_max_s, max: 0.5}        # each found within 0.5 s of its start
  - {metric: faults_undetected, max: 0}
  - {metric: fault_false_alarms, max: 0}
  - {metric: heading_estimate_error_max_deg, max: 2.0}    # measured vs. true heading, throughout
  - {metric: horizontal_estimate_error_max_m, max: 0.3}
  - {metric: hold_horizontal_error_max_m, max: 0.91}
  - {metric: diverged, max: 0}
