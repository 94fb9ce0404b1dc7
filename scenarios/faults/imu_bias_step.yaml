# A step of the gyros' bias in hover at 20 m over the grass: 2 deg/s in roll, -2 in pitch and
# 3 in yaw from 20 s to 45 s. The vision sensor is not told: its monitor compares the gyros'
# mean rates over 2 s with the rates the AHRS attitude's and its own heading's change give, and
# reports `gyro_bias`. The rate loops fly the biased rates; the attitude and heading loops above
# them take the offset out, so the hold stays within ADS-33E's desired box.
seed: 1
duration_s: 60
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
faults:
  - {at_s: 20, until_s: 45, imu_gyro_bias_dps: [2, -2, 3]}
criteria:
  - {metric: fault_detection_time_max_s, max: 1.5}        # found within 1.5 s of its start (image time)
  - {metric: faults_undetected, max: 0}
  - {metric: fault_false_alarms, max: 0}
  - {metric: horizontal_estimate_error_max_m, max: 0.3}   # measured vs. true, throughout
  - {metric: heading_estimate_error_max_deg, max: 1.0}
  - {metric: hold_horizontal_error_max_m, max: 0.91}      # true position: ADS-33E desired
  - {metric: hold_height_error_max_m, max: 0.61}
  - {metric: diverged, max: 0}
