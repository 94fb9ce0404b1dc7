# expect: initial.altitude: unknown key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude: 20}
