# file: scenes/negative_size.yaml
# expect: boxes.0.length_m:
seed: 1
duration_s: 1
scene: scenes/negative_size.yaml
initial: {altitude_m: 20}
