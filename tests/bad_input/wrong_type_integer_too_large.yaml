# expect: rates.imu_hz: integer out of range
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
rates: {imu_hz: 10000000000}
