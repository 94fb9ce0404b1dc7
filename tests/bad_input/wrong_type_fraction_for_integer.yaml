# expect: rates.imu_hz: expected an integer, got '200.5'
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
rates: {imu_hz: 200.5}
