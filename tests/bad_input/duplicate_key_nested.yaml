# expect: initial.altitude_m: duplicate key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20, altitude_m: 30}
