# A key that is a list, not a name.
# expect: vision: expected a plain name as a key
seed: 1
duration_s: 1
scene: ../../scenes/grass.yaml
initial: {altitude_m: 20}
vision:
  ? [tracking, min_peak]
  : 0.7
