# expect: initial.altitude_m: expected a number, got 'true'
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: true}
