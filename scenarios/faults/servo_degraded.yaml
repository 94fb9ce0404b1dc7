# Servo faults in hover at 20 m over the grass. From 20 s to 40 s the lateral cyclic's servo
# moves at a twentieth of its rate limit (0.1 of travel per second: a failed pump), through a
# 5 m sidestep at 22 s; from 45 s to 48 s the pedal's servo is stuck where it is (a jammed valve)
# through a 10 deg heading change at 45 s. The controller is not told: its servo monitor drives a
# nominal servo with the commands it sends and compares it with each servo's position transducer;
# one 0.03 of travel away 5 samples in a row is reported (servo_lat_cyclic, servo_pedal) and its
# loop flown 0.3 times as fast, its integrator held. With the full gains the slow servo turns
# the roll loop into a limit cycle (measured: 80 m off the hold point, the roll past 40 deg),
# and the heading integrator winds up against the jammed pedal (62 deg off when it frees).
seed: 1
duration_s: 60
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
faults:
  - {at_s: 20, until_s: 40, servo: lat_cyclic, servo_rate_limit_share: 0.05}
  - {at_s: 45, until_s: 48, servo: pedal, servo_stuck: true}
events:
  - {at_s: 22, east_m: 5}
  - {at_s: 45, heading_deg: 10}
criteria:
  - {metric: fault_detection_time_max_s, max: 2.5}        # the slow servo in hover's own gusts; the stuck one at once
  - {metric: faults_undetected, max: 0}
  - {metric: fault_false_alarms, max: 0}
  - {metric: horizontal_estimate_error_max_m, max: 0.3}   # measured vs. true, throughout
  - {metric: hold_horizontal_error_max_m, max: 6.0}       # the 5 m sidestep, overshot by under 1 m (no limit cycle)
  - {metric: hold_height_error_max_m, max: 0.61}
  - {metric: hold_heading_error_max_deg, max: 25}         # the turn asked of a jammed pedal
  - {metric: diverged, max: 0}
