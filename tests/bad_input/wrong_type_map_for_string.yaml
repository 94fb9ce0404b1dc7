# expect: scene: expected a string
seed: 1
duration_s: 1
scene: {file: grass.yaml}
initial: {altitude_m: 20}
