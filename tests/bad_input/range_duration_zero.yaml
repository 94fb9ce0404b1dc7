# expect: duration_s: must be in (0, 3600] s
seed: 1
duration_s: 0
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
