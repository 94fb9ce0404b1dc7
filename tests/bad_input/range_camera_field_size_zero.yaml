# expect: camera.geometry.frame_height_px: must be an even number in 64..8192
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
camera:
  geometry: {frame_height_px: 0}
