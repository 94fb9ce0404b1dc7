# expect: control.max_tilt_deg: must be > 0
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
control: {max_tilt_deg: -5, max_integral_tilt_deg: 0}
