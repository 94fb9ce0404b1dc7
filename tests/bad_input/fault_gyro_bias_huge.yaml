# expect: faults.0.imu_gyro_bias_dps: must be within 100 deg/s on each axis
seed: 1
duration_s: 10
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
faults:
  - {at_s: 5, imu_gyro_bias_dps: [0, 0, 1000]}
