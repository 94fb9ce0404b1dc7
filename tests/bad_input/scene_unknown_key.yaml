# file: scenes/unknown_key.yaml
# expect: ground.extent: unknown key
seed: 1
duration_s: 1
scene: scenes/unknown_key.yaml
initial: {altitude_m: 20}
