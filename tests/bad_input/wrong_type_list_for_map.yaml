# expect: vision: expected a map of keys
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
vision: [tracking, ncc]
