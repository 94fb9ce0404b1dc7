# expect: scene: 'scenes/no_such_scene.yaml'
# expect: file not found
seed: 1
duration_s: 1
scene: scenes/no_such_scene.yaml
initial: {altitude_m: 20}
