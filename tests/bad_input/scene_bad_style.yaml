# file: scenes/bad_style.yaml
# expect: ground.style: must be one of
seed: 1
duration_s: 1
scene: scenes/bad_style.yaml
initial: {altitude_m: 20}
