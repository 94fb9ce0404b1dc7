# expect: duration_s: duplicate key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
duration_s: 30
initial: {altitude_m: 20}
