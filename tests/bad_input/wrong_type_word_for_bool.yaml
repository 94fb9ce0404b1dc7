# expect: initial.on_ground: expected true or false, got 'sometimes'
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20, on_ground: sometimes}
