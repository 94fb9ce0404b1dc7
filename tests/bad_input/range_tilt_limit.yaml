# expect: control.max_tilt_deg: must be < 30 deg
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
control: {max_tilt_deg: 45}
