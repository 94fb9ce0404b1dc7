# expect: seed: expected a non-negative integer, got '-1'
seed: -1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
