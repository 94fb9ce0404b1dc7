# expect: durration_s: unknown key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
durration_s: 2
initial: {altitude_m: 20}
