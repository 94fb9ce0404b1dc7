# Steps of the IMU's biases in hover at 20 m over the grass: the gyros' by 2 deg/s in roll, -2 in
# pitch and 3 in yaw from 20 s to 45 s, then the accelerometers' by 0.3, -0.3 and 0.2 m/s^2
# from 50 s to 65 s. The vision sensor is not told: its monitor compares the gyros' rates,
# turned to Euler rates and integrated over 2 s, with the AHRS attitude's and its own heading's
# change (gyro_bias), and the accelerometers' specific force, turned to NED and integrated, with
# its velocity's change over 5 s (accel_bias: the slope of their difference). The rate loops fly
# the biased rates, the attitude and heading loops above them take the offset out; the biased
# accelerometers hold the helicopter off by 0.3 m until they are found, and then the velocity
# held is the estimate's alone (no longer complemented by them): 0.02 m again within 2 s.
seed: 1
duration_s: 70
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20, heading_deg: 0, north_m: 0, east_m: 0}
metrics: {settle_s: 5}
faults:
  - {at_s: 20, until_s: 45, imu_gyro_bias_dps: [2, -2, 3]}
  - {at_s: 50, until_s: 65, imu_accel_bias_mps2: [0.3, -0.3, 0.2]}
criteria:
  - {metric: fault_detection_time_max_s, max: 3.0}        # gyros 0.68 s, accelerometers 2.5 s (image time)
  - {metric: faults_undetected, max: 0}
  - {metric: fault_false_alarms, max: 0}
  - {metric: horizontal_estimate_error_max_m, max: 0.3}   # measured vs. true, throughout
  - {metric: heading_estimate_error_max_deg, max: 1.0}
  - {metric: hold_horizontal_error_max_m, max: 0.91}      # true position: ADS-33E desired
  - {metric: hold_height_error_max_m, max: 0.61}
  - {metric: diverged, max: 0}
