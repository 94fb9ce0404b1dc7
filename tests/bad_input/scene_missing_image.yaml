# file: scenes/missing_image.yaml
# expect: ground.image.image_path:
# expect: no such file
seed: 1
duration_s: 1
scene: scenes/missing_image.yaml
initial: {altitude_m: 20}
