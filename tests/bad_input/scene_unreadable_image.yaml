# file: scenes/unreadable_image.yaml
# expect: ground.image.image_path:
# expect: cannot be read as an image
seed: 1
duration_s: 1
scene: scenes/unreadable_image.yaml
initial: {altitude_m: 20}
