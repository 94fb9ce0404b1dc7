# expect: rates.imu_hz: must divide dynamics_hz
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
rates: {imu_hz: 300}
