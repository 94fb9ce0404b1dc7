# expect: initial.altitude_m: must be in 2..500 m
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 900}
