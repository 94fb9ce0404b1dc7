# expect: duration_s: expected a number, got 'ten'
seed: 1
duration_s: ten
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
