# expect: vision.tracking.min_peek: unknown key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
vision:
  tracking: {min_peek: 0.7}
