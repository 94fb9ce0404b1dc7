# expect: render_backend: must be 'software' or 'device'
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
render_backend: gpu
initial: {altitude_m: 20}
